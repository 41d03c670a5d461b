#pragma once
// Stated models of what the rig's transducers see, shared by the simulated rig (dry runs) and the
// example-log generator: a powder bed in the annular cell, and the seal friction measured by the
// tare. Because their steady state is known exactly, a reduction can be checked against it.
#include <utility>
#include <vector>

#include "profile/rig_profile.hpp"

namespace rheo::plant {

// The bed's steady response. τ/σ_n follows the μ(I) law of Jop, Forterre & Pouliquen (2006),
// μ(I) = μ_s + (μ_2 − μ_s) / (1 + I_0 / I), with I = γ̇ d / √(σ_n / ρ_p); μ_s rises with moisture
// (liquid-bridge cohesion) as μ_s = mu_s_dry + mu_s_per_pct * moisture_pct.
struct PowderModel {
  double moisture_pct = 14.0;
  double mu_s_dry = 0.42;
  double mu_s_per_pct = 0.012;
  double mu_2 = 0.95;
  double I_0 = 0.06;
  double particle_d_mm = 0.30;
  double particle_density_kg_m3 = 1450;
  double bed_height_mm = 3.0;            // δ at rest
  double dilation_mm_s = 0.0006;         // δ grows by this times γ̇ (mm per s⁻¹)
  double Fn_at_rest_N = 1.5;             // normal load cell reading on a resting bed; < 0 = tension
  double Fn_per_shear_rate_N_s = 0.003;  // dilatant push on the plate, N per s⁻¹
  // When given, τ/σ_n follows this simulated curve instead of μ(I): points (γ̇ in 1/s, τ/σ) of a
  // curve simulated at curve_sigma_Pa (rheo simulate --json), mapped to the bed's σ_n at the same
  // inertial number (GDR MiDi 2004) and linear in log γ̇ between points, held beyond its ends; times
  // curve_scale (the fill's packing factor). So that a dry run with nothing added meets the
  // simulation within its noise.
  std::vector<std::pair<double, double>> curve_rate_ratio;
  // When given with the curve, the bed's packing follows it too: points (γ̇ in 1/s, solid fraction φ)
  // of the same simulation. The bed height is then δ_rest · φ(slowest point)/φ(γ̇) (the grains'
  // volume is conserved) and dilation_mm_s is not used, so that the height the simulation predicts
  // is the height recorded when nothing is added.
  std::vector<std::pair<double, double>> curve_rate_solid_fraction;
  double curve_sigma_Pa = 0;
  double curve_scale = 1;
};

// Seal and bearing friction seen with the plate lifted (physics catalogue C12): f_t = a + b n.
struct SealFriction {
  double Fn_N = 0.05;
  double Ft_N = 0.30;
  double Ft_per_rpm_N = 0.0015;
};

struct SteadyTruth {
  double setpoint_rpm, gamma_dot_per_s, sigma_Pa, tau_Pa, ratio, Fn_N, Ft_N, tare_Fn_N, tare_Ft_N, bed_height_mm;
};

// μ_s of a powder: mu_s_dry + mu_s_per_pct * moisture_pct.
double static_friction(const PowderModel& powder);

// τ/σ of the bed at a shear rate and normal stress: the simulated curve when it has one, else μ(I).
double bed_ratio(const PowderModel& powder, double gamma_dot_per_s, double sigma_Pa);

// The model's exact steady state at one cell speed on one rig (what a perfect reduction returns).
SteadyTruth steady_truth(const profile::RigProfile& rig, const PowderModel& powder, const SealFriction& seal,
                         double speed_rpm);

// The tangential force whose torque balances τ (Eq. 3 solved for F_t).
double Ft_for_tau(const profile::Geometry& g, double tau_Pa);

// Torque the sheared bed and the seal put on the cell, N m: the tangential load cell holds the
// plate against it at the moment arm, so T = F_t L (the reaction of Eq. 3's torque balance).
double cell_torque_Nm(const profile::Geometry& g, double Ft_N);

}  // namespace rheo::plant
