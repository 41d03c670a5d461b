#include "report/visits.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "report/json_number.hpp"

namespace rheo::report {
namespace {

void put_channel(nlohmann::ordered_json& j, const std::string& name, const reduction::WindowChannel* c) {
  const auto value = [&](double v) { return c ? number_or_null(v) : nlohmann::ordered_json(nullptr); };
  j[name + "_mean"] = value(c ? c->mean : 0);
  j[name + "_sd"] = value(c ? c->sd : 0);
  j[name + "_se"] = value(c ? c->se : 0);
  j[name + "_lag1"] = value(c ? c->lag1 : 0);
}

void put_tare(nlohmann::ordered_json& j, const std::string& prefix, const std::optional<reduction::RecordedTare>& t) {
  const auto value = [&](auto v) { return t ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  j[prefix + "_rep"] = value(t ? t->rep : 0);
  j[prefix + "_leg"] = value(t ? reduction::to_string(t->leg) : "");
  j[prefix + "_t_mid_s"] = value(t ? t->t_mid_s : 0.0);
  j[prefix + "_Fn_N"] = value(t ? t->Fn_N : 0.0);
  j[prefix + "_Ft_N"] = value(t ? t->Ft_N : 0.0);
}

std::string csv_field(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
  if (v.is_number_unsigned()) return fmt::format("{}", v.get<unsigned long long>());
  if (v.is_number()) return fmt::format("{}", v.get<double>());
  return v.get<std::string>();
}

}  // namespace

std::vector<std::string> extra_channels(const reduction::VisitTable& table) {
  std::vector<std::string> names;
  for (const auto& v : table.visits)
    for (const auto& [name, c] : v.extra)
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  return names;
}

nlohmann::ordered_json visit_json(const reduction::Visit& v, const std::vector<std::string>& extra_channels) {
  nlohmann::ordered_json j;
  j["log"] = v.log;
  j["log_index"] = v.log_index;
  j["moisture_pct"] = v.moisture_pct ? nlohmann::ordered_json(*v.moisture_pct) : nlohmann::ordered_json(nullptr);
  j["setpoint_rpm"] = v.setpoint_rpm;
  j["rep"] = v.rep;
  j["leg"] = reduction::to_string(v.leg);
  j["visit_in_leg"] = v.visit_in_leg;
  j["segment_index"] = v.segment_index;
  j["t_begin_s"] = v.t_begin_s;
  j["t_end_s"] = v.t_end_s;
  j["t_mid_s"] = v.t_mid_s;
  j["elapsed_s"] = v.elapsed_s;
  j["steady_s"] = v.steady_s;
  j["strain"] = v.strain;
  j["strain_window"] = v.strain_window;
  j["samples"] = v.Fn_N.samples;
  put_channel(j, "Fn_N", &v.Fn_N);
  put_channel(j, "Ft_N", &v.Ft_N);
  put_channel(j, "delta_mm", &v.delta_mm);
  put_channel(j, "n_rpm", &v.n_rpm);
  for (const auto& name : extra_channels) {
    const auto it = v.extra.find(name);
    put_channel(j, name, it == v.extra.end() ? nullptr : &it->second);
  }
  j["Ft_variance_N2"] = v.Ft_variance_N2;
  j["Ft_dominant_hz"] = v.Ft_dominant_hz;
  j["Ft_peak_to_noise"] = v.Ft_peak_to_noise;
  j["tare_Fn_N"] = v.tare.Fn_N;
  j["tare_Ft_N"] = v.tare.Ft_N;
  j["tare_same_repetition"] = v.tare.same_repetition;
  j["tare_interpolated"] = v.tare.interpolated;
  j["tare_lower_rpm"] = v.tare.lower_rpm;
  j["tare_upper_rpm"] = v.tare.upper_rpm;
  j["tare_t_mid_s"] = v.tare_t_mid_s;
  put_tare(j, "tare_before", v.tare_before);
  put_tare(j, "tare_after", v.tare_after);
  j["gamma_dot_per_s"] = v.stresses.gamma_dot_per_s;
  j["sigma_Pa"] = v.stresses.sigma_Pa;
  j["tau_Pa"] = v.stresses.tau_Pa;
  j["equation"] = reduction::to_string(v.stresses.equation);
  j["ratio"] = number_or_null(v.ratio);
  j["ratio_se"] = number_or_null(v.ratio_se);
  return j;
}

nlohmann::ordered_json visits_json(const reduction::VisitTable& table) {
  const auto extras = extra_channels(table);
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& v : table.visits) out.push_back(visit_json(v, extras));
  return out;
}

void write_visits_csv(const reduction::VisitTable& table, std::ostream& out) {
  const auto extras = extra_channels(table);
  // The header comes from a visit's own keys, so that CSV and JSON cannot disagree; an empty
  // table still gets it.
  const nlohmann::ordered_json header = visit_json(reduction::Visit{}, extras);
  bool first = true;
  for (const auto& [key, value] : header.items()) {
    out << (first ? "" : ",") << key;
    first = false;
  }
  out << "\n";
  for (const auto& v : table.visits) {
    const auto j = visit_json(v, extras);
    first = true;
    for (const auto& [key, value] : j.items()) {
      out << (first ? "" : ",") << csv_field(value);
      first = false;
    }
    out << "\n";
  }
}

}  // namespace rheo::report
