#include "diagnose/baseline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rheo::diagnose {

Baseline::Baseline(std::vector<SimulatedCurve> curves, std::vector<std::size_t> curve_of_log,
                   const VisitColumns& visits)
    : curves_(std::move(curves)),
      curve_of_log_(std::move(curve_of_log)),
      d_m_(visits.particle_d_mm * 1e-3),
      rho_(visits.particle_density_kg_m3) {
  if (curves_.empty()) throw std::runtime_error("diagnosis: no simulated curve");
  for (auto& c : curves_) {
    if (c.points.size() < 2)
      throw std::runtime_error(fmt::format("{}: a simulated curve needs at least two points", c.source));
    std::sort(c.points.begin(), c.points.end(),
              [](const SimulatedPoint& a, const SimulatedPoint& b) { return a.gamma_dot_per_s < b.gamma_dot_per_s; });
    if (!(c.sigma_Pa > 0))
      throw std::runtime_error(fmt::format("{}: the curve's normal stress is not known", c.source));
  }
  for (std::size_t i = 0; i < visits.size(); ++i) {
    log_of_visit_.push_back(static_cast<std::size_t>(visits.log[i]));
    sigma_of_visit_.push_back(visits.sigma_Pa[i]);
  }
}

double Baseline::mapped_rate(std::size_t visit, double gamma_dot_per_s) const {
  const auto& c = curves_[curve_index(visit)];
  // Equal inertial number at the two normal stresses (GDR MiDi 2004): γ̇_sim = γ̇ √(σ_sim/σ_n).
  return gamma_dot_per_s * std::sqrt(c.sigma_Pa / std::max(sigma_of_visit_[visit], 1.0));
}

double Baseline::inertial_number(std::size_t visit, double gamma_dot_per_s) const {
  // I = γ̇ d √(ρ_p / σ) (GDR MiDi 2004).
  return gamma_dot_per_s * d_m_ * std::sqrt(rho_ / std::max(sigma_of_visit_[visit], 1.0));
}

double Baseline::ratio_at(std::size_t visit, double gamma_dot_per_s) const {
  const auto& pts = curves_[curve_index(visit)].points;
  const double g = mapped_rate(visit, gamma_dot_per_s);
  if (g <= pts.front().gamma_dot_per_s) return pts.front().ratio;
  if (g >= pts.back().gamma_dot_per_s) return pts.back().ratio;
  const auto hi = std::upper_bound(pts.begin(), pts.end(), g,
                                   [](double x, const SimulatedPoint& p) { return x < p.gamma_dot_per_s; });
  const auto lo = hi - 1;
  const double w =
      (std::log(g) - std::log(lo->gamma_dot_per_s)) / (std::log(hi->gamma_dot_per_s) - std::log(lo->gamma_dot_per_s));
  return lo->ratio + w * (hi->ratio - lo->ratio);
}

double Baseline::solid_fraction_at(std::size_t visit, double gamma_dot_per_s) const {
  const auto& pts = curves_[curve_index(visit)].points;
  for (const auto& p : pts)
    if (!(p.solid_fraction > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double g = mapped_rate(visit, gamma_dot_per_s);
  if (g <= pts.front().gamma_dot_per_s) return pts.front().solid_fraction;
  if (g >= pts.back().gamma_dot_per_s) return pts.back().solid_fraction;
  const auto hi = std::upper_bound(pts.begin(), pts.end(), g,
                                   [](double x, const SimulatedPoint& p) { return x < p.gamma_dot_per_s; });
  const auto lo = hi - 1;
  const double w =
      (std::log(g) - std::log(lo->gamma_dot_per_s)) / (std::log(hi->gamma_dot_per_s) - std::log(lo->gamma_dot_per_s));
  return lo->solid_fraction + w * (hi->solid_fraction - lo->solid_fraction);
}

double Baseline::ratio_variance_at(std::size_t visit, double gamma_dot_per_s) const {
  // Var(Σ w_k s_k) = Σ w_k² se_k² for independent points.
  const auto se = point_se();
  double var = 0;
  for (const auto& [point, weight] : points_read(visit, gamma_dot_per_s))
    var += weight * weight * se[point] * se[point];
  return var;
}

std::vector<std::pair<std::size_t, double>> Baseline::points_read(std::size_t visit, double gamma_dot_per_s) const {
  const std::size_t c = curve_index(visit);
  std::size_t first = 0;
  for (std::size_t k = 0; k < c; ++k) first += curves_[k].points.size();
  const auto& pts = curves_[c].points;
  const double g = mapped_rate(visit, gamma_dot_per_s);
  if (g <= pts.front().gamma_dot_per_s) return {{first, 1.0}};
  if (g >= pts.back().gamma_dot_per_s) return {{first + pts.size() - 1, 1.0}};
  const auto hi = std::upper_bound(pts.begin(), pts.end(), g,
                                   [](double x, const SimulatedPoint& p) { return x < p.gamma_dot_per_s; });
  const auto k = static_cast<std::size_t>(hi - pts.begin());
  const double w = (std::log(g) - std::log(pts[k - 1].gamma_dot_per_s)) /
                   (std::log(hi->gamma_dot_per_s) - std::log(pts[k - 1].gamma_dot_per_s));
  return {{first + k - 1, 1 - w}, {first + k, w}};
}

std::vector<double> Baseline::point_se() const {
  std::vector<double> se;
  for (const auto& c : curves_) {
    bool all = true;
    for (const auto& p : c.points) all = all && p.ratio_se > 0;
    for (const auto& p : c.points) se.push_back(all ? p.ratio_se : 0.0);
  }
  return se;
}

bool Baseline::has_solid_fraction() const {
  for (const auto& c : curves_)
    for (const auto& p : c.points)
      if (!(p.solid_fraction > 0)) return false;
  return true;
}

void Baseline::check_coverage(const VisitColumns& visits) const {
  for (std::size_t i = 0; i < visits.size(); ++i) {
    const auto& c = curves_[curve_index(i)];
    const double g = mapped_rate(i, visits.gamma_dot_per_s[i]);
    const double top = c.points.back().gamma_dot_per_s;
    const double bottom = c.points.front().gamma_dot_per_s;
    if (g > top * 1.0001) {
      throw std::runtime_error(fmt::format(
          "{}: the visit at {:.0f} rpm (γ̇ {:.1f} 1/s at σ_n {:.0f} Pa) maps to {:.1f} 1/s on the curve {} (simulated "
          "at σ {:.0f} Pa), above its highest rate {:.1f} 1/s; a curve is never extrapolated: simulate higher rates",
          visits.log_sources[visits.log[i]], visits.setpoint_rpm[i], visits.gamma_dot_per_s[i], visits.sigma_Pa[i], g,
          c.source, c.sigma_Pa, top));
    }
    if (g < bottom * 0.9999) {
      const double I = inertial_number(i, visits.gamma_dot_per_s[i]);
      if (I >= quasi_static_inertial_number) {
        throw std::runtime_error(fmt::format(
            "{}: the visit at {:.0f} rpm maps to {:.2f} 1/s, below the lowest simulated rate {:.2f} 1/s of {}, and its "
            "inertial number {:.1e} is not quasi-static (< {:.0e}), so the plateau cannot be held there: simulate "
            "lower "
            "rates",
            visits.log_sources[visits.log[i]], visits.setpoint_rpm[i], g, bottom, c.source, I,
            quasi_static_inertial_number));
      }
    }
  }
}

nlohmann::json Baseline::describe() const {
  nlohmann::json j;
  j["mapping"] =
      "a curve simulated at σ_sim predicts a visit at σ_n at the same inertial number: γ̇ ↦ γ̇ √(σ_sim/σ_n) "
      "(GDR MiDi 2004); linear in log γ̇ between points; held below the lowest point only where I < 1e-3";
  j["particle_d_mm"] = d_m_ * 1e3;
  j["particle_density_kg_m3"] = rho_;
  j["curves"] = nlohmann::json::array();
  for (const auto& c : curves_) {
    j["curves"].push_back({{"source", c.source},
                           {"sigma_Pa", c.sigma_Pa},
                           {"points", c.points.size()},
                           {"gamma_dot_min_per_s", c.points.front().gamma_dot_per_s},
                           {"gamma_dot_max_per_s", c.points.back().gamma_dot_per_s}});
  }
  return j;
}

}  // namespace rheo::diagnose
