#pragma once
// One force log of a concealed-effect case, sample by sample: the drive (ramps, slip), the bed
// (the simulated curve mapped through I, a calibration, the hidden effect's mechanism, heating,
// drying), the seal, and the transducers (AR(1) noise, drift, quantisation), through a whole test
// plan with fills, work speeds, the lifted-plate tare and idle rows.
#include <cstdint>
#include <string>
#include <vector>

#include "forcelog/force_log.hpp"
#include "profile/rig_profile.hpp"
#include "prove/curve.hpp"

namespace rheo::prove {

// What one log of a design runs.
struct LogDesign {
  double moisture_pct = 14;             // wet basis, at filling
  double added_load_N = 0;              // weight on the plate, read by the normal load cell (Eq. 1)
  double bed_height_mm = 3;             // δ set at filling
  std::vector<double> speeds_rpm;       // work visits in the order run (repeats allowed)
  std::vector<double> tare_speeds_rpm;  // lifted-plate tare visits (each once)
  int repetitions = 3;                  // fills of the cell
  bool temp_channel = false;            // a thermocouple in the bed (temp_c)
  bool current_channel = false;         // the inverter's current (drive_current_a)
  bool moisture_after = true;           // the bed weighed / oven-dried after the run
  double work_dwell_s = 45;
  double tare_dwell_s = 30;
};

// The hidden effect's parameters (only those of `effect` are used; zero = off) with the
// material and instrument constants every case shares.
struct Hidden {
  std::string effect = "none";
  // A1 capillary cohesion: Willett bridge -> Rumpf cohesion, times the wet-contact share.
  double wet_contact_share = 0;  // scales the Rumpf cohesion (availability of free water)
  double formation_time_s = 0;   // τ_f of rate-limited formation (0: instantaneous)
  double contact_time_k = 0.5;   // k_t in t_c = k_t/γ̇
  // A2 lubrication (Boyer μ(J))
  double eta_Pa_s = 0;
  // A3 rate-dependent contact friction
  double friction_drop = 0;        // μ0 − μ∞ of the contacts
  double slip_speed_c_m_s = 0.02;  // v_c
  double stribeck_exponent = 3;    // m
  double slip_speed_factor = 0.3;  // c_v in v = c_v γ̇ d
  // A4 rolling resistance
  double mu_r = 0;
  // A5 softening
  double soft_friction_drop = 0;  // glassy − rubbery contact friction
  double soft_width_K = 8;        // a_T
  // B6 μ(I) missing from the DEM
  double mu2_minus_mus = 0;
  double I0 = 0.279;
  // B8 cohesion fading with I
  double cohesion_Pa = 0;
  double fade_I = 0.01;
  // B9 shear band
  double band_width_mm = 0;
  // B10 dilatancy beyond the DEM's
  double dphi_dI = 0;
  double transient_strain = 0.5;  // γ_c of the LVDT start-up transient
  // C11 motor slip (uncompensated)
  double slip_rpm_per_N = 0;  // cell rpm lost per N of tangential load-cell force
  // C12 seal friction: load part and Stribeck speed part
  double seal_load_N_per_kPa = 0;
  double seal_stribeck_N = 0;
  double seal_stribeck_rpm = 40;
  // C13 wall slip
  double mu_w = 0;               // long-time wall friction (0: no slip)
  double mu_w_clog_rise = 0.05;  // μ_w starts this fraction higher and clogs down
  double clog_time_s = 1500;
  // C14 radial variation with a tapered gap
  double taper_mm = 0;
  bool radial_integral = false;
  // C15 load-cell drift
  double drift_N_per_h = 0;  // the trend's size; its direction is drift_sign
  double drift_sign = 1;
  double drift_walk_N_per_sqrt_h = 0;
  // C16 centrifugal / vibration weakening
  double weakening_at_300rpm = 0;
  // C17 moisture loss
  double drying_rate_per_s = 0;
  double moisture_eq_pct = 9;
  // C18 frictional heating: ratio sensitivity to the bed temperature
  double dratio_dT_per_K = 0;
};

struct Calibration {
  double offset = 0;  // a
  double gain = 1;    // b: ratio = b · ratio_curve + a
};

// Constants of the material and the instrument shared by every case ([K]/[E] values, see the
// catalogue's section 0).
struct MaterialConstants {
  double d_mm = 0.30;           // semolina d50
  double density_kg_m3 = 1450;  // grain density
  double porosity = 0.45;
  double surface_tension_N_m = 0.072;
  double contact_angle_deg = 40;
  double asperity_gap_um = 5;
  double bound_water_dry_basis = 0.118;    // GAB monolayer of semolina (Erbaş et al. 2005)
  double wet_contacts = 5;                 // Z_w in 3D
  double bulk_per_contact_friction = 0.5;  // dμ_bulk/dμ_contact of a dense granular flow [K, approx.]
  double ratio_per_moisture_pct = 0.012;   // moisture dependence of τ/σ (plant/bed_model.hpp)
  double ambient_C = 22;
  double heat_capacity_J_K = 250;  // bed and the trough ring it touches [E]: slow enough to pass the steady detector
  double heat_loss_W_K = 0.5;      // to the cell and the air [E]
  double phi_3d_per_2d = 0.75;     // 3D packing over the 2D DEM's solid fraction (bed mass)
};

struct LogRecordingOptions {
  std::string material = "semolina (concealed-effect case)";
  double sample_rate_hz = 5;
  double settle_time_constant_s = 4;  // the bed's start-up transient after a speed change
  double load_time_constant_s = 0.5;  // the plate lifted or lowered, a seal-only change
  double force_noise_N = 0.01;
  double height_noise_mm = 0.004;
  double noise_correlation = 0.5;   // AR(1) coefficient per sample (kept below what trips the steady detector)
  double fill_scatter = 0.004;      // relative SD of τ/σ between fills
  double height_scatter_mm = 0.03;  // SD of the bed height set at filling (held to ±0.09 mm)
  // Relative SD of how far a fill's sheared bed stands from its poured height beyond φ(I): the
  // pour leaves its own packing, and shearing takes the bed to a state that forgets it (critical
  // state), so the dilation from rest differs from fill to fill [E: 1 % in φ between pours].
  double dilation_scatter = 0.01;
  double dilation_shift = 0;  // added to every fill's dilation draw (the footprint's response to it)
  // An effect's own noise (wall slip's slip events, stick-slip, vibration): off in the noise-free
  // recordings a truth's footprint is taken from, where one realisation of it moved the steady
  // windows the reduction chose and was counted as footprint (until 22 Dec 2026).
  bool effect_noise = true;
  double outlier_probability = 0.03;
  bool quantise = true;  // 16-bit steps over the transducers' ranges
};

// The rig's dynamics (ramps, settling, seal, lags) without its noise, the effect's own noise,
// the fills' scatter, outliers or quantisation: what a truth's footprint is recorded with.
LogRecordingOptions noise_free_recording();

struct RecordedLog {
  forcelog::ForceLog log;
  std::vector<std::string> outlier_visits;  // "rep R S rpm"
  double moisture_after_pct = 0;
  double max_temperature_C = 0;
};

RecordedLog record_log(const LogDesign& design, const Hidden& hidden, const Calibration& calibration,
                       const BedCurve& curve, const profile::RigProfile& rig, std::uint64_t seed,
                       const LogRecordingOptions& options = {}, const MaterialConstants& material = {});

// The bed's steady τ/σ at a true rate, stress, moisture and temperature, with the hidden bulk
// effect and the calibration (no instrument effect, no fill scatter): what the tests check the
// mechanisms against.
double bed_ratio(const Hidden& hidden, const Calibration& calibration, const BedCurve& curve,
                 const MaterialConstants& material, double gamma_dot_per_s, double sigma_Pa, double moisture_pct,
                 double temperature_C, double moisture_start_pct);

// Static capillary cohesion (Pa) at a moisture (wet basis, %): Willett's bridge at that moisture's
// free water, Rumpf's sum, times the wet-contact share.
double capillary_cohesion_Pa(const MaterialConstants& material, double moisture_pct, double wet_contact_share);

}  // namespace rheo::prove
