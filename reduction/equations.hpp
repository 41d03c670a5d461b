#pragma once
// The paper's Eqs. 1-4 (Opalinski, Chutkowski & Hassanpour 2016, section 2.2): from the mean
// transducer readings of a steady window and the rig geometry to stresses and the shear rate.
#include "profile/rig_profile.hpp"

namespace rheo::reduction {

// Which of the paper's normal-stress equations applies, chosen by the sign of F_n.
enum class NormalStressEquation { eq1_compression, eq2_tension };

// Mean readings of one steady window of a work segment, and the matched tare readings.
struct CellReadings {
  double Fn_N = 0;       // normal load cell, signed: > 0 compression, < 0 tension
  double Ft_N = 0;       // tangential load cell at the moment arm
  double tare_Fn_N = 0;  // f_n: normal reading with the plate lifted, same setpoint
  double tare_Ft_N = 0;  // f_t: tangential reading with the plate lifted, same setpoint
  double bed_height_mm = 0;
  double speed_rpm = 0;
};

struct CellStresses {
  double sigma_Pa = 0;         // σ_n, Eq. 1 or 2
  double tau_Pa = 0;           // τ, Eq. 3
  double gamma_dot_per_s = 0;  // γ̇, Eq. 4
  NormalStressEquation equation = NormalStressEquation::eq1_compression;
};

// π (R_o² − R_i²): the area over which the plate presses the bed (denominator of Eqs. 1-2).
double annulus_area_m2(const profile::Geometry& g);

// σ_n from the plate weight and the normal load cell. Eq. 1 (compression) and Eq. 2 (tension)
// with |F_n|; see the definition for why they are one signed formula.
double normal_stress_Pa(const profile::Geometry& g, double Fn_N, double tare_Fn_N,
                        NormalStressEquation* used = nullptr);
// τ = 3 (F_t − f_t) L / (2π (R_o³ − R_i³)), Eq. 3: uniform shear stress over the annulus.
double shear_stress_Pa(const profile::Geometry& g, double Ft_N, double tare_Ft_N);
// γ̇ = u / δ = π d n / δ with n in revolutions per second, Eq. 4.
double shear_rate_per_s(const profile::Geometry& g, double speed_rpm, double bed_height_mm);

CellStresses cell_stresses(const profile::Geometry& g, const CellReadings& r);

const char* to_string(NormalStressEquation e);

}  // namespace rheo::reduction
