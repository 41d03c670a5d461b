#include "report/points.hpp"

#include <fmt/format.h>

#include <cmath>

#include "report/json_number.hpp"

namespace rheo::report {
namespace {

nlohmann::ordered_json optional_or_null(const std::optional<double>& v) {
  return v ? number_or_null(*v) : nlohmann::ordered_json(nullptr);
}
nlohmann::ordered_json sd_or_null(const reduction::Summary& s) {
  return s.n >= 2 ? nlohmann::ordered_json(s.sd) : nlohmann::ordered_json(nullptr);
}

std::string csv_number(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) return fmt::format("{}", v.get<double>());
  return v.get<std::string>();
}

const char* const kColumns[] = {"source",
                                "rig",
                                "material",
                                "moisture_pct",
                                "setpoint_rpm",
                                "gamma_dot_per_s",
                                "gamma_dot_sd_per_s",
                                "tau_Pa",
                                "tau_sd_Pa",
                                "tau_ci95_Pa",
                                "sigma_Pa",
                                "sigma_sd_Pa",
                                "sigma_ci95_Pa",
                                "ratio",
                                "ratio_sd",
                                "ratio_ci95",
                                "n_reps",
                                "bed_height_mm",
                                "steady_s",
                                "steady_min_s",
                                "tare_Fn_N",
                                "tare_Ft_N",
                                "tare_interpolated",
                                "equation",
                                "anova_p_tau",
                                "anova_p_ratio"};

}  // namespace

nlohmann::ordered_json points_json(const reduction::Reduction& reduction) {
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (const auto& log : reduction.logs) {
    for (const auto& p : log.points) {
      nlohmann::ordered_json j;
      j["source"] = log.source;
      j["rig"] = log.rig;
      j["material"] = p.material;
      j["moisture_pct"] = optional_or_null(p.moisture_pct);
      j["setpoint_rpm"] = p.setpoint_rpm;
      j["gamma_dot_per_s"] = p.gamma_dot_per_s.mean;
      j["gamma_dot_sd_per_s"] = sd_or_null(p.gamma_dot_per_s);
      j["tau_Pa"] = p.tau_Pa.mean;
      j["tau_sd_Pa"] = sd_or_null(p.tau_Pa);
      j["tau_ci95_Pa"] = optional_or_null(p.tau_Pa.ci95_half);
      j["sigma_Pa"] = p.sigma_Pa.mean;
      j["sigma_sd_Pa"] = sd_or_null(p.sigma_Pa);
      j["sigma_ci95_Pa"] = optional_or_null(p.sigma_Pa.ci95_half);
      j["ratio"] = p.ratio.mean;
      j["ratio_sd"] = sd_or_null(p.ratio);
      j["ratio_ci95"] = optional_or_null(p.ratio.ci95_half);
      j["n_reps"] = p.tau_Pa.n;
      j["bed_height_mm"] = p.bed_height_mm.mean;
      j["steady_s"] = p.steady_s;
      j["steady_min_s"] = p.steady_min_s;
      j["tare_Fn_N"] = p.tare.Fn_N;
      j["tare_Ft_N"] = p.tare.Ft_N;
      j["tare_interpolated"] = p.tare.interpolated;
      j["equation"] = p.equation;
      j["anova_p_tau"] = optional_or_null(p.anova_p_tau);
      j["anova_p_ratio"] = optional_or_null(p.anova_p_ratio);
      points.push_back(std::move(j));
    }
  }
  return points;
}

void write_points_csv(const reduction::Reduction& reduction, std::ostream& out) {
  const nlohmann::ordered_json points = points_json(reduction);
  bool first = true;
  for (const char* c : kColumns) {
    out << (first ? "" : ",") << c;
    first = false;
  }
  out << "\n";
  for (const auto& p : points) {
    first = true;
    for (const char* c : kColumns) {
      out << (first ? "" : ",") << csv_number(p.at(c));
      first = false;
    }
    out << "\n";
  }
}

void write_points_table(const reduction::Reduction& reduction, std::ostream& out) {
  for (const auto& log : reduction.logs) {
    out << fmt::format("{}  ({}{}, rig {})\n", log.source, log.material.empty() ? "material not given" : log.material,
                       log.moisture_pct ? fmt::format(", {:g} % moisture", *log.moisture_pct) : "", log.rig);
    out << fmt::format("  {:>7} {:>8} {:>17} {:>17} {:>15} {:>2} {:>7} {:>9}\n", "n_rpm", "γ̇_1/s", "τ_Pa ± SD",
                       "σ_n_Pa ± SD", "τ/σ_n ± SD", "n", "steady", "ANOVA p");
    for (const auto& p : log.points) {
      out << fmt::format(
          "  {:>7g} {:>8.1f} {:>8.0f} ± {:<6.0f} {:>8.0f} ± {:<6.0f} {:>6.3f} ± {:<6.3f} {:>2} {:>6.0f}s {:>9}\n",
          p.setpoint_rpm, p.gamma_dot_per_s.mean, p.tau_Pa.mean, p.tau_Pa.sd, p.sigma_Pa.mean, p.sigma_Pa.sd,
          p.ratio.mean, p.ratio.sd, p.tau_Pa.n, p.steady_s,
          p.anova_p_ratio ? fmt::format("{:.2g}", *p.anova_p_ratio) : "-");
    }
  }
}

nlohmann::ordered_json reduction_parameters_json(const reduction::Reduction& reduction,
                                                 const std::vector<profile::RigProfile>& rigs,
                                                 const reduction::ReduceOptions& options) {
  nlohmann::ordered_json j;
  j["skip_unsteady"] = options.skip_unsteady;
  j["tare_policy"] = "same repetition, else mean at setpoint, else linear interpolation; refuse outside";
  j["anova"] = !reduction.anova.empty();
  nlohmann::ordered_json profiles = nlohmann::ordered_json::array();
  for (const auto& r : rigs) {
    const auto& s = r.steady_state;
    profiles.push_back({{"rig", r.id},
                        {"sha256", r.sha256},
                        {"steady_state",
                         {{"window_s", s.window_s},
                          {"max_drift_N", s.max_drift_N},
                          {"max_drift_rel", s.max_drift_rel},
                          {"drift_z", s.drift_z},
                          {"max_sd_N", s.max_sd_N},
                          {"max_sd_rel", s.max_sd_rel}}},
                        {"speed_resolution_rpm", r.speed.resolution_rpm}});
  }
  j["profiles"] = profiles;
  return j;
}

}  // namespace rheo::report
