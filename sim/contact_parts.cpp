#include "sim/contact_parts.hpp"

#include <algorithm>
#include <cmath>

namespace rheo::sim {
namespace detail {
// Overlap at which a Hertz contact carries the force F: inverse of F = 4/3 E* sqrt(R*) d^{3/2}.
double hertz_overlap_m(const ElasticPair& e, double radius_eff_m, double force_N) {
  const double coefficient = 4.0 / 3.0 * e.youngs_eff_Pa * std::sqrt(radius_eff_m);
  return std::pow(force_N / coefficient, 2.0 / 3.0);
}
double sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }
}  // namespace detail

ElasticPair elastic_pair(double shear_modulus_Pa, double poisson) {
  // Same material on both sides: E = 2 G (1 + nu); E* = E / (2 (1 - nu^2)) = G / (1 - nu);
  // G* = G / (2 (2 - nu)) (Johnson, Contact Mechanics, 1985, Eqs. 4.22 and 7.33).
  ElasticPair e;
  e.youngs_eff_Pa = shear_modulus_Pa / (1.0 - poisson);
  e.shear_eff_Pa = shear_modulus_Pa / (2.0 * (2.0 - poisson));
  e.poisson = poisson;
  return e;
}

double HertzNormal::tangent_stiffness_N_m(double radius_eff_m, double normal_force_N) const {
  const double overlap = detail::hertz_overlap_m(elastic_, radius_eff_m, normal_force_N);
  return 2.0 * elastic_.youngs_eff_Pa * std::sqrt(radius_eff_m * overlap);
}

double HertzNormal::critical_time_step_s(const ContactScale& s) const {
  // 1/omega of the stiffest normal oscillation: the tangent stiffness at the largest expected
  // force, on the lightest pair.
  const double k = tangent_stiffness_N_m(s.radius_eff_max_m, s.force_max_N);
  return std::sqrt(s.mass_eff_min_kg / k);
}

TsujiDamping::TsujiDamping(ElasticPair elastic, double restitution)
    : elastic_(elastic),
      alpha_(std::sqrt(2.0) * alpha_of_restitution(restitution)),
      stiffness_sqrt_(std::sqrt(4.0 / 3.0 * elastic.youngs_eff_Pa)) {}

double TsujiDamping::alpha_of_restitution(double e) {
  // LAMMPS pair granular, `damping tsuji`: the polynomial fit of Tsuji, Tanaka & Ishida (1992)
  // alpha(e) = 1.2728 - 4.2783 e + 11.087 e^2 - 22.348 e^3 + 27.467 e^4 - 18.022 e^5 + 4.8218 e^6.
  const double e2 = e * e, e3 = e2 * e, e4 = e3 * e, e5 = e4 * e, e6 = e5 * e;
  return 1.2728 - 4.2783 * e + 11.087 * e2 - 22.348 * e3 + 27.467 * e4 - 18.022 * e5 + 4.8218 * e6;
}

double TsujiDamping::critical_time_step_s(const ContactScale& s) const {
  // A damped oscillator integrated by velocity Verlet is stable for dt < (2/omega)(sqrt(1+z^2)-z)
  // (z the damping ratio); we state (sqrt(1+z^2)-z)/omega with z = alpha sqrt(k_sec/k_tan) / 2.
  const double overlap = detail::hertz_overlap_m(elastic_, s.radius_eff_max_m, s.force_max_N);
  const double a = std::sqrt(s.radius_eff_max_m * overlap);
  const double k_tan = 2.0 * elastic_.youngs_eff_Pa * a;
  const double k_sec = 4.0 / 3.0 * elastic_.youngs_eff_Pa * a;
  const double z = alpha_ * std::sqrt(k_sec / k_tan) / 2.0;
  return (std::sqrt(1.0 + z * z) - z) * std::sqrt(s.mass_eff_min_kg / k_tan);
}

double MindlinTangential::critical_time_step_s(const ContactScale& s) const {
  // Tangential oscillation of two disks couples their spins: 1/m_t = sum(1/m + r^2/I) = 3/m*
  // for disks (I = m r^2 / 2), so m_t = m*/3.
  const double overlap = detail::hertz_overlap_m(elastic_, s.radius_eff_max_m, s.force_max_N);
  const double k_t = 8.0 * elastic_.shear_eff_Pa * std::sqrt(s.radius_eff_max_m * overlap);
  return std::sqrt(s.mass_eff_min_kg / 3.0 / k_t);
}

void RollingConstantTorque::apply(const ContactGeometry& c, ContactHistory&, ContactForce& f) const {
  if (c.overlap_m <= 0) return;
  // Ai, Chen, Rotter & Ooi (2011), Powder Technol. 206:269, model A, Eq. 5.
  f.rolling_moment_Nm +=
      -rolling_friction_ * c.radius_eff_m * std::abs(f.normal_N) * detail::sign(c.relative_spin_rad_s);
}

void RollingElasticPlastic::apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const {
  if (c.overlap_m <= 0) {
    h.rolling_moment_Nm = 0;
    return;
  }
  // Ai et al. (2011) model C, Eqs. 8-13: spring k_r = 2.25 k_n mu_r^2 R*^2, limit
  // M_m = mu_r R* |F_n|, viscous part C_r = eta_r 2 sqrt(I_r k_r) while the spring holds.
  const double k_r =
      2.25 * f.normal_stiffness_N_m * rolling_friction_ * rolling_friction_ * c.radius_eff_m * c.radius_eff_m;
  const double limit = rolling_friction_ * c.radius_eff_m * std::abs(f.normal_N);
  h.rolling_moment_Nm -= k_r * c.relative_spin_rad_s * c.time_step_s;
  double damping = 0;
  if (std::abs(h.rolling_moment_Nm) >= limit) {
    h.rolling_moment_Nm = detail::sign(h.rolling_moment_Nm) * limit;
  } else {
    damping = -rolling_damping_ * 2.0 * std::sqrt(c.rolling_inertia_kgm2 * k_r) * c.relative_spin_rad_s;
  }
  f.rolling_moment_Nm += h.rolling_moment_Nm + damping;
}

double RollingElasticPlastic::critical_time_step_s(const ContactScale& s) const {
  if (hertz_ == nullptr || rolling_friction_ <= 0) return ContactPart::critical_time_step_s(s);
  const double k_n = hertz_->tangent_stiffness_N_m(s.radius_eff_max_m, s.force_max_N);
  const double k_r = 2.25 * k_n * rolling_friction_ * rolling_friction_ * s.radius_eff_max_m * s.radius_eff_max_m;
  return std::sqrt(s.rolling_inertia_min_kgm2 / k_r);
}

void RollingSlipEq16::apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const {
  if (c.overlap_m <= 0) {
    h.rolling_moment_Nm = 0;
    return;
  }
  // Our reading of the paper's Eq. 16 [unverified]: rolling spring k_s R*^2 with the Mindlin
  // stiffness k_s = 8 G* a, slipping at mu_rol R* |F_n|.
  const double k_r = 8.0 * elastic_.shear_eff_Pa * f.contact_radius_m * c.radius_eff_m * c.radius_eff_m;
  const double limit = rolling_friction_ * c.radius_eff_m * std::abs(f.normal_N);
  h.rolling_moment_Nm -= k_r * c.relative_spin_rad_s * c.time_step_s;
  if (std::abs(h.rolling_moment_Nm) > limit) h.rolling_moment_Nm = detail::sign(h.rolling_moment_Nm) * limit;
  f.rolling_moment_Nm += h.rolling_moment_Nm;
}

double RollingSlipEq16::critical_time_step_s(const ContactScale& s) const {
  if (rolling_friction_ <= 0) return ContactPart::critical_time_step_s(s);
  const double overlap = detail::hertz_overlap_m(elastic_, s.radius_eff_max_m, s.force_max_N);
  const double k_r =
      8.0 * elastic_.shear_eff_Pa * std::sqrt(s.radius_eff_max_m * overlap) * s.radius_eff_max_m * s.radius_eff_max_m;
  return std::sqrt(s.rolling_inertia_min_kgm2 / k_r);
}

}  // namespace rheo::sim
