#include "sim/compare.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rheo::sim {
namespace {

const nlohmann::json& point_array(const nlohmann::json& j, const std::string& source) {
  if (j.is_array()) return j;
  if (j.is_object() && j.contains("points") && j["points"].is_array()) return j["points"];
  throw InputError(InputLocation{source, 0, "points"},
                   "expected a JSON array of points or an object with a \"points\" array");
}

double field(const nlohmann::json& p, const char* name, const std::string& source, std::size_t index) {
  if (!p.contains(name) || !p[name].is_number())
    throw InputError(InputLocation{source, 0, "points[" + std::to_string(index) + "]." + name}, "expected a number");
  return p[name].get<double>();
}

}  // namespace

std::vector<MeasuredPoint> measured_points(const nlohmann::json& j, const std::string& source) {
  std::vector<MeasuredPoint> out;
  const auto& array = point_array(j, source);
  for (std::size_t k = 0; k < array.size(); ++k) {
    const auto& p = array[k];
    MeasuredPoint m;
    m.material = p.value("material", std::string{});
    m.moisture_pct = p.contains("moisture_pct") && p["moisture_pct"].is_number() ? p["moisture_pct"].get<double>() : 0;
    m.gamma_dot_per_s = field(p, "gamma_dot_per_s", source, k);
    m.ratio = field(p, "ratio", source, k);
    m.ratio_sd = p.contains("ratio_sd") && p["ratio_sd"].is_number() ? p["ratio_sd"].get<double>() : 0;
    m.n_reps = p.contains("n_reps") && p["n_reps"].is_number_integer() ? p["n_reps"].get<int>() : 0;
    if (!(m.gamma_dot_per_s > 0))
      throw InputError(InputLocation{source, 0, "points[" + std::to_string(k) + "].gamma_dot_per_s"},
                       "expected a positive shear rate");
    out.push_back(m);
  }
  return out;
}

std::vector<SimulatedPoint> simulated_points(const nlohmann::json& j, const std::string& source) {
  std::vector<SimulatedPoint> out;
  const auto& array = point_array(j, source);
  for (std::size_t k = 0; k < array.size(); ++k) {
    SimulatedPoint s{field(array[k], "gamma_dot_per_s", source, k), field(array[k], "ratio", source, k), std::nullopt};
    if (array[k].contains("ratio_se")) {
      const auto& se = array[k]["ratio_se"];
      // A NaN is written by nlohmann as null: a point too short for an SE reads as unknown.
      if (se.is_number() && std::isfinite(se.get<double>()) && se.get<double>() >= 0)
        s.ratio_se = se.get<double>();
      else if (!se.is_null())
        throw InputError(InputLocation{source, 0, "points[" + std::to_string(k) + "].ratio_se"},
                         "expected a standard error >= 0 (or null)");
    }
    if (!(s.gamma_dot_per_s > 0))
      throw InputError(InputLocation{source, 0, "points[" + std::to_string(k) + "].gamma_dot_per_s"},
                       "expected a positive shear rate");
    out.push_back(s);
  }
  if (out.empty()) throw InputError(InputLocation{source, 0, "points"}, "expected at least one point");
  return out;
}

std::optional<double> interpolate_ratio(const std::vector<SimulatedPoint>& curve, double gamma_dot) {
  if (curve.empty()) return std::nullopt;
  if (curve.size() == 1)
    return std::abs(curve[0].gamma_dot_per_s - gamma_dot) <= 1e-9 * gamma_dot ? std::optional<double>(curve[0].ratio)
                                                                              : std::nullopt;
  if (gamma_dot < curve.front().gamma_dot_per_s * (1 - 1e-9) || gamma_dot > curve.back().gamma_dot_per_s * (1 + 1e-9))
    return std::nullopt;
  for (std::size_t k = 1; k < curve.size(); ++k) {
    if (gamma_dot <= curve[k].gamma_dot_per_s * (1 + 1e-9)) {
      const double a = std::log(curve[k - 1].gamma_dot_per_s), b = std::log(curve[k].gamma_dot_per_s);
      const double w = b > a ? std::clamp((std::log(gamma_dot) - a) / (b - a), 0.0, 1.0) : 0.0;
      return curve[k - 1].ratio + w * (curve[k].ratio - curve[k - 1].ratio);
    }
  }
  return curve.back().ratio;
}

Comparison compare(const std::vector<MeasuredPoint>& measured, std::vector<SimulatedPoint> simulated) {
  std::sort(simulated.begin(), simulated.end(),
            [](const SimulatedPoint& a, const SimulatedPoint& b) { return a.gamma_dot_per_s < b.gamma_dot_per_s; });
  Comparison c;
  for (const auto& m : measured) {
    const auto s = interpolate_ratio(simulated, m.gamma_dot_per_s);
    if (!s) {
      ++c.outside_range;
      continue;
    }
    c.points.push_back({m, *s, m.ratio - *s});
  }
  if (c.points.empty()) return c;
  double mean = 0;
  for (const auto& p : c.points) mean += p.measured.ratio;
  mean /= static_cast<double>(c.points.size());
  double ss_res = 0, ss_tot = 0;
  for (const auto& p : c.points) {
    ss_res += p.residual * p.residual;
    ss_tot += (p.measured.ratio - mean) * (p.measured.ratio - mean);
  }
  c.rmse = std::sqrt(ss_res / static_cast<double>(c.points.size()));
  c.r_squared = ss_tot > 0 ? 1 - ss_res / ss_tot : (ss_res == 0 ? 1.0 : 0.0);
  return c;
}

}  // namespace rheo::sim
