#pragma once
// What the diagnosis fits: one row per visit of a setpoint, as plain columns, with the
// simulated curve already looked up at each visit's conditions (baseline.hpp).
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"

namespace rheo::diagnose {

struct VisitColumns {
  std::size_t size() const { return ratio.size(); }

  std::vector<double> ratio, ratio_se;  // measured τ/σ_n and its window standard error
  // The simulation's own variance at each visit (its curve's SE interpolated); 0 when the curve
  // has none. The locating step weighs by it; the fit treats it as shared (model.hpp).
  std::vector<double> simulation_var;
  std::vector<double> gamma_dot_per_s, sigma_Pa, tau_Pa, n_rpm, delta_mm, Ft_N, Fn_N;
  std::vector<double> delta_se_mm;   // the bed height's window standard error
  std::vector<double> moisture_pct;  // the log's moisture (NaN when unknown)
  std::vector<double> elapsed_s, strain;
  std::vector<double> tare_gap_s;                      // window centre minus the matched tare's centre
  std::vector<double> tare_lower_rpm, tare_upper_rpm;  // the tares the match used (equal: same setpoint)
  // The matched tare as read: F_t (N) and its centre time (s from the log's start), and whether it
  // is the fill's own tare at the visit's setpoint (not interpolated, not another fill's).
  std::vector<double> tare_Ft_N, tare_t_s;
  std::vector<char> tare_own;
  std::vector<double> Ft_variance_N2;
  std::vector<int> log, fill, leg, rep;  // leg: 0 up, 1 down, 2 single; fill = (log, rep)
  std::vector<double> setpoint_rpm;
  std::map<std::string, std::vector<double>> channels;  // extra channels present on every visit
  std::size_t fills = 0, logs = 0;
  std::vector<std::string> log_sources;
  std::vector<std::optional<double>> moisture_after_pct;  // per log
  bool curves_give_solid_fraction = false;                // every simulated point has φ: the bed height can be fitted

  // Geometry and grains, for the inertial number and the mean radius.
  double particle_d_mm = 0.3, particle_density_kg_m3 = 1450;
  double inner_radius_mm = 40, outer_radius_mm = 55, mean_radius_mm = 47.5, area_m2 = 2.089e-3,
         torque_factor_Pa_per_N = 0;  // τ per N of F_t
};

// The variance of visit i's τ/σ about the calibrated simulation, apart from the fills' offsets:
// its window SE, the simulation's own (as if independent per visit), and the scatter σ_r².
inline double visit_variance(const VisitColumns& v, std::size_t i, double sigma_r2) {
  const double sim = v.simulation_var.empty() ? 0.0 : v.simulation_var[i];
  return v.ratio_se[i] * v.ratio_se[i] + sim + sigma_r2;
}

// Distinct values of a column (sorted), and how far apart the extremes are relative to the mean.
std::vector<double> distinct(const std::vector<double>& v, double relative_tolerance = 0.02);
double relative_span(const std::vector<double>& v);

}  // namespace rheo::diagnose
