#pragma once
// The simulation's side of the diagnosis: a simulated τ/σ(γ̇) curve, made at one normal stress,
// predicts a visit at another through the inertial number I = γ̇ d √(ρ_p/σ) (GDR MiDi 2004): the
// same I at σ_n means the curve's rate γ̇ √(σ_sim/σ_n). Between points the curve is linear in
// log γ̇; below its lowest point it is held there only in the quasi-static regime (I < 1e-3),
// and it is never extrapolated above its highest point.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "diagnose/data.hpp"

namespace rheo::diagnose {

inline constexpr double quasi_static_inertial_number = 1e-3;

class Baseline {
 public:
  // `curve_of_log[k]` is the index into `curves` that predicts log k.
  Baseline(std::vector<SimulatedCurve> curves, std::vector<std::size_t> curve_of_log, const VisitColumns& visits);

  // Simulated τ/σ for visit i as if it had been sheared at `gamma_dot_per_s` (its own σ_n).
  // Outside the curve the end value is held (candidates that move the rate axis may probe there;
  // the visits' own rates were checked by check_coverage).
  double ratio_at(std::size_t visit, double gamma_dot_per_s) const;
  // The curve's rate that has the same inertial number as this visit at this rate.
  double mapped_rate(std::size_t visit, double gamma_dot_per_s) const;
  // The curve's solid fraction φ for visit i sheared at `gamma_dot_per_s`, interpolated as τ/σ
  // is; NaN when the curve does not give φ at every point.
  double solid_fraction_at(std::size_t visit, double gamma_dot_per_s) const;
  // The variance of the simulated τ/σ for visit i at `gamma_dot_per_s` from the curve's own
  // standard errors (independent points, linear interpolation in log γ̇); 0 when the curve does
  // not give an SE at every point.
  double ratio_variance_at(std::size_t visit, double gamma_dot_per_s) const;
  // The simulated points visit i reads at `gamma_dot_per_s`, as (point, weight) with the points
  // numbered over all curves (curve 0's first, then curve 1's, ...), and each point's SE.
  std::vector<std::pair<std::size_t, double>> points_read(std::size_t visit, double gamma_dot_per_s) const;
  std::vector<double> point_se() const;
  bool has_solid_fraction() const;
  double inertial_number(std::size_t visit, double gamma_dot_per_s) const;
  std::size_t curve_index(std::size_t visit) const { return curve_of_log_[log_of_visit_[visit]]; }
  std::size_t curves() const { return curves_.size(); }

  // Throws std::runtime_error naming the log and the curve when a visit's mapped rate is above
  // the curve's highest rate, or below its lowest outside the quasi-static regime.
  void check_coverage(const VisitColumns& visits) const;

  nlohmann::json describe() const;

 private:
  std::vector<SimulatedCurve> curves_;
  std::vector<std::size_t> curve_of_log_;
  std::vector<std::size_t> log_of_visit_;
  std::vector<double> sigma_of_visit_;
  double d_m_, rho_;
};

}  // namespace rheo::diagnose
