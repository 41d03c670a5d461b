#include "sim/moist_parts.hpp"

#include <algorithm>
#include <cmath>

namespace rheo::sim {

double bridge_volume_fraction(const Material& m) {
  if (m.bridge_volume_fraction > 0) return m.bridge_volume_fraction;
  // Catalogue A1: V_b = 2 V_p (rho_s / rho_w) max(0, X - X_b) / Z_w, X and X_b on a dry basis
  // (kg water per kg dry solid); the factor 2 because each bridge takes liquid from two grains.
  const double w = m.moisture_pct / 100.0;
  const double x = w / (1.0 - w);
  const double free_water = std::max(0.0, x - m.bound_water_pct / 100.0);
  return 2.0 * (m.density_kg_m3 / m.liquid_density_kg_m3) * free_water / m.wet_contacts;
}

BridgeLiquid bridge_liquid(const Material& m) {
  BridgeLiquid b;
  b.volume_fraction = bridge_volume_fraction(m);
  b.contact_angle_rad = m.contact_angle_deg * M_PI / 180.0;
  return b;
}

CapillaryWillett::CapillaryWillett(BridgeLiquid liquid, double surface_tension_N_m, double formation_time_s)
    : liquid_(liquid),
      force_per_radius_(2.0 * M_PI * surface_tension_N_m * std::cos(liquid.contact_angle_rad)),
      inverse_sqrt_fraction_(liquid.volume_fraction > 0 ? 1.0 / std::sqrt(liquid.volume_fraction * 4.0 / 3.0 * M_PI)
                                                        : 0.0),
      rupture_per_radius_(liquid.rupture_per_radius()),
      formation_time_s_(formation_time_s) {}

double CapillaryWillett::force_N(double radius_eff_m, double gap_m) const {
  const double rh = 2.0 * radius_eff_m;
  // s^ = (s/2) sqrt(R_h / V) and sqrt(R_h / V) = 1 / (R_h sqrt(f_V 4/3 pi)).
  const double s_hat = 0.5 * std::max(gap_m, 0.0) * inverse_sqrt_fraction_ / rh;
  return force_per_radius_ * rh / (1.0 + 2.1 * s_hat + 10.0 * s_hat * s_hat);
}

void CapillaryWillett::apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const {
  if (liquid_.volume_fraction <= 0) return;
  double& standing = h.extra[slot_];
  double& age_s = h.extra[slot_ + 1];
  if (c.overlap_m > 0) standing = 1;  // forms on contact
  if (standing == 0) return;
  const double gap = -c.overlap_m;
  if (gap > rupture_per_radius_ * 2.0 * c.radius_eff_m) {  // Lian et al. (1993): breaks beyond s_c
    standing = 0;
    age_s = 0;
    return;
  }
  age_s += c.time_step_s;
  double force = force_N(c.radius_eff_m, gap);
  if (formation_time_s_ > 0) force *= 1.0 - std::exp(-age_s / formation_time_s_);
  f.normal_N -= force;  // attraction
}

BridgeViscous::BridgeViscous(BridgeLiquid liquid, double viscosity_Pa_s, double min_gap_m)
    : liquid_(liquid), viscosity_Pa_s_(viscosity_Pa_s), min_gap_m_(min_gap_m) {}

double BridgeViscous::normal_coefficient_Ns_m(double r, double gap_m) const {
  // Pitois et al. (2000): 6 pi eta R*^2 / h [1 - 1/sqrt(1 + V / (pi R* h^2))]^2.
  const double h = std::max(gap_m, min_gap_m_);
  const double v = liquid_.volume_m3(r);
  const double finite = 1.0 - 1.0 / std::sqrt(1.0 + v / (M_PI * r * h * h));
  return 6.0 * M_PI * viscosity_Pa_s_ * r * r / h * finite * finite;
}

double BridgeViscous::tangential_coefficient_Ns_m(double r, double gap_m) const {
  // Goldman, Cox & Brenner (1967), sphere-wall with R*: 6 pi eta R* [(8/15) ln(R*/h) + 0.9588].
  const double h = std::max(gap_m, min_gap_m_);
  return 6.0 * M_PI * viscosity_Pa_s_ * r * std::max(0.0, 8.0 / 15.0 * std::log(r / h) + 0.9588);
}

void BridgeViscous::apply(const ContactGeometry& c, ContactHistory&, ContactForce& f) const {
  const double gap = -c.overlap_m;
  if (gap >= liquid_.rupture_gap_m(c.radius_eff_m) || liquid_.volume_fraction <= 0) return;  // cut-off
  f.normal_N -= normal_coefficient_Ns_m(c.radius_eff_m, gap) * c.normal_velocity_m_s;
  f.tangential_N -= tangential_coefficient_Ns_m(c.radius_eff_m, gap) * c.tangential_velocity_m_s;
}

double BridgeViscous::critical_time_step_s(const ContactScale& s) const {
  // The strongest dashpot is at h_min on the largest pair (both coefficients grow with R*); the
  // tangential one acts on m*/3 (two disks' spins, as Mindlin's step).
  const double cn = normal_coefficient_Ns_m(s.radius_eff_max_m, min_gap_m_);
  const double ct = tangential_coefficient_Ns_m(s.radius_eff_max_m, min_gap_m_);
  return std::min(cn > 0 ? s.mass_eff_min_kg / cn : INFINITY, ct > 0 ? s.mass_eff_min_kg / 3.0 / ct : INFINITY);
}

void RateFriction::apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const {
  if (c.overlap_m <= 0) return;
  // As CoulombFriction, with the limit mu(|v_t|) |F_n|.
  const double limit = coefficient(c.tangential_velocity_m_s) * std::abs(f.normal_N);
  if (std::abs(f.tangential_N) > limit) {
    f.tangential_N = std::copysign(limit, f.tangential_N);
    h.tangential_force_N = f.tangential_N;
    f.sliding = true;
  }
}

double gordon_taylor_tg_K(const Material& m) {
  // Gordon & Taylor (1952) with wet-basis mass fractions of water w_w and solid w_s.
  const double ww = m.moisture_pct / 100.0, ws = 1.0 - ww;
  return (ws * m.tg_solid_K + m.gordon_taylor_k * ww * m.tg_water_K) / (ws + m.gordon_taylor_k * ww);
}

namespace {
double fermi(double ratio, double temperature_K, double tg_K, double width_K) {
  // After Peleg: E = E_r + (E_g - E_r) / (1 + exp((T - Tg) / a_T)), divided by E_g.
  return ratio + (1.0 - ratio) / (1.0 + std::exp((temperature_K - tg_K) / width_K));
}
}  // namespace

MoistureSoftening::MoistureSoftening(const Material& m)
    : glass_transition_K_(gordon_taylor_tg_K(m)),
      stiffness_factor_(
          fermi(m.stiffness_ratio_rubbery, m.softening_temperature_K, glass_transition_K_, m.softening_width_K)),
      friction_factor_(
          fermi(m.friction_ratio_rubbery, m.softening_temperature_K, glass_transition_K_, m.softening_width_K)) {}

void MoistureSoftening::adjust_material(Material& m) const {
  m.shear_modulus_Pa *= stiffness_factor_;  // E = 2 G (1 + nu): the same factor on E and G
  m.friction *= friction_factor_;
  m.friction_mu_static *= friction_factor_;
}

}  // namespace rheo::sim
