// The diagnosis as JSON, and simulated curves read from `rheo simulate --json`.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "diagnose/diagnosis.hpp"

namespace rheo::diagnose {
namespace {

nlohmann::json fit_json(const FitSummary& f) {
  return {{"rmse", f.rmse},
          {"rmse_with_fill_offsets", f.rmse_with_fill_offsets},
          {"r_squared", f.r_squared},
          {"chi2_red", f.chi2_red},
          {"bic", f.bic},
          {"heldout_rmse", std::isfinite(f.heldout_rmse) ? nlohmann::json(f.heldout_rmse) : nlohmann::json(nullptr)}};
}

double number_at(const nlohmann::json& j, const char* key, const std::string& where, const std::string& source) {
  if (!j.contains(key) || !j[key].is_number())
    throw std::runtime_error(fmt::format("{}: {} needs a number '{}'", source, where, key));
  return j[key].get<double>();
}

}  // namespace

nlohmann::json to_json(const Diagnosis& d) {
  nlohmann::json j;
  j["verdict"] = d.verdict;
  j["effects"] = d.effects;
  if (d.mismatch) {
    j["mismatch"] = {{"axis", d.mismatch->axis}, {"from", d.mismatch->from},       {"to", d.mismatch->to},
                     {"size", d.mismatch->size}, {"p_value", d.mismatch->p_value}, {"text", d.mismatch->text}};
  } else {
    j["mismatch"] = nullptr;
  }
  j["fit_before"] = fit_json(d.fit_before);
  j["fit_after"] = fit_json(d.fit_after);
  j["parameters"] = nlohmann::json::object();
  for (const auto& [name, p] : d.parameters)
    j["parameters"][name] = {
        {"value", p.value}, {"ci95_low", p.ci95_low}, {"ci95_high", p.ci95_high}, {"unit", p.unit}};
  j["candidates"] = nlohmann::json::array();
  for (const auto& c : d.candidates) {
    nlohmann::json cj = {{"id", c.id}, {"constrained", c.constrained}};
    if (c.constrained) {
      cj["delta_bic"] = c.delta_bic;
      cj["heldout_rmse"] = std::isfinite(c.heldout_rmse) ? nlohmann::json(c.heldout_rmse) : nlohmann::json(nullptr);
      cj["visit_heldout_rmse"] =
          std::isfinite(c.visit_heldout_rmse) ? nlohmann::json(c.visit_heldout_rmse) : nlohmann::json(nullptr);
      cj["heldout_share"] = c.heldout_share;
      cj["footprint"] = c.footprint;
      if (c.speed_footprint > 0) cj["speed_footprint"] = c.speed_footprint;
      if (c.height_footprint_mm > 0) {
        cj["height_footprint_mm"] = c.height_footprint_mm;
        cj["height_heldout_mm"] = c.height_heldout_mm;
      }
      cj["supported"] = c.supported;
      cj["parameters"] = c.parameters;
    } else {
      cj["why_not"] = c.why_not;
    }
    j["candidates"].push_back(cj);
  }
  j["separating_measurement"] = d.separating_measurement;
  j["baseline"] = d.baseline;
  j["text"] = d.text;
  return j;
}

SimulatedCurve simulated_curve_from_json(const nlohmann::json& j, const std::string& source) {
  SimulatedCurve c;
  c.source = source;
  const nlohmann::json* points = nullptr;
  if (j.is_object() && j.contains("points")) points = &j["points"];
  if (j.is_array()) points = &j;
  if (!points || !points->is_array())
    throw std::runtime_error(
        fmt::format("{}: not a simulated curve (expected the JSON of `rheo simulate --json`: an "
                    "object with \"points\")",
                    source));
  double sigma_sum = 0;
  std::size_t k = 0;
  for (const auto& p : *points) {
    const std::string where = fmt::format("point {}", ++k);
    SimulatedPoint s;
    s.gamma_dot_per_s = number_at(p, "gamma_dot_per_s", where, source);
    s.ratio = number_at(p, "ratio", where, source);
    if (!(s.gamma_dot_per_s > 0) || !(s.ratio > 0))
      throw std::runtime_error(fmt::format("{}: {} has a rate or ratio that is not positive", source, where));
    if (p.contains("ratio_se") && p["ratio_se"].is_number()) s.ratio_se = p["ratio_se"].get<double>();
    if (p.contains("solid_fraction") && p["solid_fraction"].is_number())
      s.solid_fraction = p["solid_fraction"].get<double>();
    if (p.contains("sigma_Pa") && p["sigma_Pa"].is_number()) sigma_sum += p["sigma_Pa"].get<double>();
    c.points.push_back(s);
  }
  if (c.points.size() < 2)
    throw std::runtime_error(fmt::format("{}: a simulated curve needs at least two points", source));
  // rheo simulate writes its rates in the order it ran them (often downwards): sorted here, once.
  std::sort(c.points.begin(), c.points.end(),
            [](const SimulatedPoint& a, const SimulatedPoint& b) { return a.gamma_dot_per_s < b.gamma_dot_per_s; });
  if (j.is_object() && j.contains("parameters")) {
    const auto& par = j["parameters"];
    if (par.contains("cell")) {
      const auto& cell = par["cell"];
      if (cell.contains("normal-stress-Pa")) c.sigma_Pa = cell["normal-stress-Pa"].get<double>();
      if (cell.contains("diameter-mean-mm")) c.particle_d_mm = cell["diameter-mean-mm"].get<double>();
    }
    if (par.contains("material") && par["material"].contains("density"))
      c.particle_density_kg_m3 = par["material"]["density"].get<double>();
  }
  if (j.is_object() && j.contains("sigma_Pa") && j["sigma_Pa"].is_number()) c.sigma_Pa = j["sigma_Pa"].get<double>();
  if (!(c.sigma_Pa > 0) && sigma_sum > 0) c.sigma_Pa = sigma_sum / static_cast<double>(c.points.size());
  if (!(c.sigma_Pa > 0))
    throw std::runtime_error(
        fmt::format("{}: the curve does not say its normal stress (parameters.cell.normal-stress-Pa "
                    "or sigma_Pa)",
                    source));
  if (j.is_object() && j.contains("moisture_pct") && j["moisture_pct"].is_number())
    c.moisture_pct = j["moisture_pct"].get<double>();
  return c;
}

}  // namespace rheo::diagnose
