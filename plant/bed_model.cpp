#include "plant/bed_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "reduction/equations.hpp"

namespace rheo::plant {

double Ft_for_tau(const profile::Geometry& g, double tau_Pa) {
  const double ro = g.outer_radius_mm * 1e-3, ri = g.inner_radius_mm * 1e-3, arm = g.moment_arm_mm * 1e-3;
  return tau_Pa * 2 * std::numbers::pi * (ro * ro * ro - ri * ri * ri) / (3 * arm);  // Eq. 3 solved for F_t
}

double cell_torque_Nm(const profile::Geometry& g, double Ft_N) {
  return Ft_N * g.moment_arm_mm * 1e-3;  // torque balance at the moment arm (Opalinski et al. 2016, Eq. 3)
}

namespace {

// A quantity of the simulated curve at the bed's rate and normal stress: same inertial number, so
// the curve's rate is γ̇ √(σ_sim/σ_n) (GDR MiDi 2004); linear in log γ̇, held beyond the ends.
double along_curve(const std::vector<std::pair<double, double>>& c, const PowderModel& p, double gamma_dot_per_s,
                   double sigma_Pa) {
  const double g = gamma_dot_per_s * std::sqrt(p.curve_sigma_Pa / std::max(sigma_Pa, 1.0));
  if (g <= c.front().first) return c.front().second;
  if (g >= c.back().first) return c.back().second;
  std::size_t k = 1;
  while (c[k].first < g) ++k;
  const double w = std::log(g / c[k - 1].first) / std::log(c[k].first / c[k - 1].first);
  return c[k - 1].second + w * (c[k].second - c[k - 1].second);
}

double curve_ratio(const PowderModel& p, double gamma_dot_per_s, double sigma_Pa) {
  return along_curve(p.curve_rate_ratio, p, gamma_dot_per_s, sigma_Pa);
}

// δ at γ̇: the curve's packing when it has one (grain volume conserved: δ φ = δ_rest φ_rest, with
// the slowest simulated point as the resting packing), else the stated linear dilation.
double bed_height_at(const PowderModel& p, double gamma_dot_per_s, double sigma_Pa) {
  const auto& phi = p.curve_rate_solid_fraction;
  if (phi.empty()) return p.bed_height_mm + p.dilation_mm_s * gamma_dot_per_s;
  return p.bed_height_mm * phi.front().second / along_curve(phi, p, gamma_dot_per_s, sigma_Pa);
}

}  // namespace

double static_friction(const PowderModel& p) { return p.mu_s_dry + p.mu_s_per_pct * p.moisture_pct; }

double bed_ratio(const PowderModel& powder, double gamma_dot_per_s, double sigma_Pa) {
  if (!powder.curve_rate_ratio.empty()) return powder.curve_scale * curve_ratio(powder, gamma_dot_per_s, sigma_Pa);
  const double I = gamma_dot_per_s * powder.particle_d_mm * 1e-3 / std::sqrt(sigma_Pa / powder.particle_density_kg_m3);
  const double mu_s = static_friction(powder);
  return mu_s + (powder.mu_2 - mu_s) / (1 + powder.I_0 / I);  // μ(I): Jop, Forterre & Pouliquen 2006, Eq. 2
}

SteadyTruth steady_truth(const profile::RigProfile& rig, const PowderModel& powder, const SealFriction& seal,
                         double speed_rpm) {
  SteadyTruth s{};
  s.setpoint_rpm = speed_rpm;
  s.tare_Fn_N = seal.Fn_N;
  s.tare_Ft_N = seal.Ft_N + seal.Ft_per_rpm_N * speed_rpm;
  // δ, γ̇ and σ_n depend on each other (dilation, the dilatant push on the plate); four fixed-point
  // passes converge far below the noise.
  s.bed_height_mm = powder.bed_height_mm;
  for (int pass = 0; pass < 5; ++pass) {
    s.gamma_dot_per_s = reduction::shear_rate_per_s(rig.geometry, speed_rpm, s.bed_height_mm);
    s.Fn_N =
        powder.Fn_at_rest_N + (powder.Fn_at_rest_N >= 0 ? 1 : -1) * powder.Fn_per_shear_rate_N_s * s.gamma_dot_per_s;
    s.sigma_Pa = reduction::normal_stress_Pa(rig.geometry, s.Fn_N, s.tare_Fn_N);
    if (pass < 4) s.bed_height_mm = bed_height_at(powder, s.gamma_dot_per_s, s.sigma_Pa);
  }
  s.ratio = bed_ratio(powder, s.gamma_dot_per_s, s.sigma_Pa);
  s.tau_Pa = s.ratio * s.sigma_Pa;
  s.Ft_N = Ft_for_tau(rig.geometry, s.tau_Pa) + s.tare_Ft_N;
  return s;
}

}  // namespace rheo::plant
