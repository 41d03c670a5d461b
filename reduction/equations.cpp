#include "reduction/equations.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rheo::reduction {
namespace {
constexpr double m_per_mm = 1e-3;
}

double annulus_area_m2(const profile::Geometry& g) {
  const double ro = g.outer_radius_mm * m_per_mm, ri = g.inner_radius_mm * m_per_mm;
  return std::numbers::pi * (ro * ro - ri * ri);  // Opalinski et al. 2016, Eqs. 1-2 denominator
}

double normal_stress_Pa(const profile::Geometry& g, double Fn_N, double tare_Fn_N, NormalStressEquation* used) {
  // The printed Eq. 2, σ = (W − F_n − f_n)/A, takes F_n as the magnitude of a tensile reading;
  // with F_n signed (> 0 compression) both equations are σ = (W + F_n − f_n)/A. We keep the two
  // branches explicit so that every point records which equation of the paper it used.
  const double area = annulus_area_m2(g);
  if (Fn_N >= 0) {
    if (used) *used = NormalStressEquation::eq1_compression;
    return (g.plate_weight_N + Fn_N - tare_Fn_N) / area;  // Opalinski et al. 2016, Eq. 1
  }
  if (used) *used = NormalStressEquation::eq2_tension;
  return (g.plate_weight_N - std::abs(Fn_N) - tare_Fn_N) / area;  // Opalinski et al. 2016, Eq. 2
}

double shear_stress_Pa(const profile::Geometry& g, double Ft_N, double tare_Ft_N) {
  const double ro = g.outer_radius_mm * m_per_mm, ri = g.inner_radius_mm * m_per_mm;
  const double arm_m = g.moment_arm_mm * m_per_mm;
  // Torque (F_t − f_t) L balanced by a uniform τ over the annulus: Opalinski et al. 2016, Eq. 3.
  return 3.0 * (Ft_N - tare_Ft_N) * arm_m / (2.0 * std::numbers::pi * (ro * ro * ro - ri * ri * ri));
}

double shear_rate_per_s(const profile::Geometry& g, double speed_rpm, double bed_height_mm) {
  if (!(bed_height_mm > 0)) throw std::domain_error("bed height must be positive for Eq. 4");
  const double rev_per_s = speed_rpm / 60.0;
  // u = π d n (mean circumferential speed), γ̇ = u / δ: Opalinski et al. 2016, Eq. 4.
  return std::numbers::pi * g.mean_diameter_mm * rev_per_s / bed_height_mm;
}

CellStresses cell_stresses(const profile::Geometry& g, const CellReadings& r) {
  CellStresses s;
  s.sigma_Pa = normal_stress_Pa(g, r.Fn_N, r.tare_Fn_N, &s.equation);
  s.tau_Pa = shear_stress_Pa(g, r.Ft_N, r.tare_Ft_N);
  s.gamma_dot_per_s = shear_rate_per_s(g, r.speed_rpm, r.bed_height_mm);
  return s;
}

const char* to_string(NormalStressEquation e) { return e == NormalStressEquation::eq1_compression ? "Eq. 1" : "Eq. 2"; }

}  // namespace rheo::reduction
