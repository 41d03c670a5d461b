#pragma once
// The physical laws the concealed-effect generator puts into its recordings, one function each,
// in SI units unless a name says otherwise. They follow docs/reference/physics-catalogue.md
// (section ids A1..C18) and are written here from the sources, apart from the diagnosis's own
// candidate models (diagnose/), which this module never calls or copies.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace rheo::prove::physics {

// Inertial number I = γ̇ d / √(σ/ρ_p) (GDR MiDi 2004).
inline double inertial_number(double gamma_dot_per_s, double d_m, double density_kg_m3, double sigma_Pa) {
  return gamma_dot_per_s * d_m / std::sqrt(sigma_Pa / density_kg_m3);
}

// The rate at which a curve simulated at σ_sim has the inertial number of rate γ̇ at σ:
// γ̇_sim = γ̇ √(σ_sim/σ), same grains (GDR MiDi 2004: μ and φ are functions of I alone).
inline double rate_at_same_inertial_number(double gamma_dot_per_s, double sigma_sim_Pa, double sigma_Pa) {
  return gamma_dot_per_s * std::sqrt(sigma_sim_Pa / sigma_Pa);
}

// Pendular bridge volume from the moisture above the bound water, V_b = 2 V_p (ρ_s/ρ_w)
// max(0, X − X_b)/Z_w with X and X_b on a dry basis (catalogue A1, [E]).
inline double bridge_volume_m3(double d_m, double solid_density_kg_m3, double moisture_dry_basis,
                               double bound_water_dry_basis, double wet_contacts_per_grain) {
  const double grain_volume = std::numbers::pi * d_m * d_m * d_m / 6;
  return 2 * grain_volume * (solid_density_kg_m3 / 1000.0) * std::max(0.0, moisture_dry_basis - bound_water_dry_basis) /
         wet_contacts_per_grain;
}

// Willett et al. (2000), Langmuir 16:9396: F = 2π R Γ cos θ / (1 + 2.1 ŝ + 10 ŝ²), ŝ = (s/2)√(R/V),
// R = 2R1R2/(R1+R2) (= the grain radius for equal grains: F0 = π d Γ cos θ at contact).
inline double willett_bridge_force_N(double radius_m, double surface_tension_N_m, double contact_angle_rad,
                                     double volume_m3, double gap_m) {
  if (volume_m3 <= 0) return 0;
  const double s_hat = (gap_m / 2) * std::sqrt(radius_m / volume_m3);
  return 2 * std::numbers::pi * radius_m * surface_tension_N_m * std::cos(contact_angle_rad) /
         (1 + 2.1 * s_hat + 10 * s_hat * s_hat);
}

// Rumpf's tensile strength of a bed of bonded grains, c ≈ (1 − ε)/ε · F_c/d² (catalogue B8, [K]).
inline double rumpf_cohesion_Pa(double porosity, double bond_force_N, double d_m) {
  return (1 - porosity) / porosity * bond_force_N / (d_m * d_m);
}

// Rate-limited bridge formation (catalogue A1, [E]): the contact lives t_c = k_t/γ̇ and the bridge
// reaches F(1 − exp(−t_c/τ_f)) of its static force.
inline double bridge_formation_fraction(double gamma_dot_per_s, double contact_time_k, double formation_time_s) {
  if (formation_time_s <= 0) return 1;
  return 1 - std::exp(-(contact_time_k / std::max(gamma_dot_per_s, 1e-9)) / formation_time_s);
}

// Velocity-dependent contact friction μ(v) = μ∞ + (μ0 − μ∞)/(1 + (v/v_c)^m) (catalogue A3,
// the rational alternative to Stribeck's exponential).
inline double rate_weakened_friction(double slip_speed_m_s, double mu_0, double mu_inf, double v_c_m_s, double m) {
  return mu_inf + (mu_0 - mu_inf) / (1 + std::pow(slip_speed_m_s / v_c_m_s, m));
}

// Boyer, Guazzelli & Pouliquen (2011) PRL 107:188301: μ(J) = μ1 + (μ2 − μ1)/(1 + J0/J) + J +
// 2.5 φ_m √J with μ1 = 0.32, μ2 = 0.7, J0 = 0.005, φ_m = 0.585; returned without μ1 (the
// viscous excess over the quasi-static friction), J = η γ̇ / σ.
inline double boyer_viscous_excess(double J) {
  if (J <= 0) return 0;
  constexpr double mu1 = 0.32, mu2 = 0.7, J0 = 0.005, phi_m = 0.585;
  return (mu2 - mu1) / (1 + J0 / J) + J + 2.5 * phi_m * std::sqrt(J);
}

// Gordon–Taylor glass transition of a plasticised solid, Tg = (w_s Tg_s + k w_w Tg_w)/(w_s + k w_w),
// w_w the wet-basis water fraction; gluten: Tg_s = 410 K, Tg_w = 136 K, k = 4.3 (catalogue A5:
// Tg ≈ 30 °C at 13 % after Fujio & Lim 1989).
inline double gordon_taylor_Tg_C(double water_fraction_wet_basis) {
  constexpr double Tg_s = 410.0, Tg_w = 136.0, k = 4.3;
  const double ww = water_fraction_wet_basis, ws = 1 - ww;
  return (ws * Tg_s + k * ww * Tg_w) / (ws + k * ww) - 273.15;
}

// Fermi (Peleg 1993) transition from glassy to rubbery: the fraction of the drop reached at T.
inline double fermi_softened_fraction(double T_C, double Tg_C, double width_K) {
  return 1 / (1 + std::exp((Tg_C - T_C) / width_K));
}

// Jop, Forterre & Pouliquen (2006) Nature 441:727: μ(I) = μs + (μ2 − μs)/(1 + I0/I), returned
// without μs.
inline double jop_excess(double I, double mu2_minus_mus, double I0) {
  if (I <= 0) return 0;
  return mu2_minus_mus / (1 + I0 / I);
}

// Lewis drying, dX/dt = −k (X − X_e), integrated exactly over dt at constant k (catalogue C17).
inline double lewis_dried(double X, double X_e, double k_per_s, double dt_s) {
  return X_e + (X - X_e) * std::exp(-k_per_s * dt_s);
}

// Arrhenius factor of the drying constant, k = k0 exp(−E_a/RT), relative to its value at T_ref
// (catalogue C17; E_a of starchy foods ≈ 30–50 kJ/mol [K]).
inline double arrhenius_factor(double T_C, double T_ref_C, double activation_J_mol) {
  constexpr double R = 8.314;
  return std::exp(activation_J_mol / R * (1 / (T_ref_C + 273.15) - 1 / (T_C + 273.15)));
}

// Soft minimum of a and b over a width w (a wall that caps τ/σ without a kink): the minimum when
// |a − b| ≫ w, min − w/2 where they meet.
inline double soft_min(double a, double b, double width) {
  return 0.5 * (a + b - std::sqrt((a - b) * (a - b) + width * width));
}

}  // namespace rheo::prove::physics
