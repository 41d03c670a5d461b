#include "prove/recording.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "forcelog/write.hpp"
#include "plant/bed_model.hpp"
#include "prove/physics.hpp"
#include "prove/random.hpp"
#include "reduction/equations.hpp"

namespace rheo::prove {
namespace {

std::string recorded_text(double v, int decimals) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  return std::string(buf, end);
}

// Seal and bearing friction with the plate lifted, f_t = a + b n (plant/bed_model.hpp's stated
// seal): linear in n, so a tare at the first and last speeds interpolates it exactly.
constexpr double seal_Ft_N = 0.30, seal_Ft_per_rpm_N = 0.0015, seal_Fn_N = 0.05;

}  // namespace

double capillary_cohesion_Pa(const MaterialConstants& m, double moisture_pct, double wet_contact_share) {
  const double d = m.d_mm * 1e-3;
  const double dry_basis = moisture_pct / (100 - moisture_pct);
  const double volume =
      physics::bridge_volume_m3(d, m.density_kg_m3, dry_basis, m.bound_water_dry_basis, m.wet_contacts);
  const double force = physics::willett_bridge_force_N(
      d / 2, m.surface_tension_N_m, m.contact_angle_deg * std::numbers::pi / 180, volume, m.asperity_gap_um * 1e-6);
  return wet_contact_share * physics::rumpf_cohesion_Pa(m.porosity, force, d);
}

double bed_ratio(const Hidden& h, const Calibration& cal, const BedCurve& curve, const MaterialConstants& m,
                 double gamma_dot, double sigma_Pa, double moisture_pct, double temperature_C,
                 double moisture_start_pct) {
  const double gd_sim = physics::rate_at_same_inertial_number(gamma_dot, curve.sigma_Pa, sigma_Pa);
  double r = cal.gain * curve.ratio_at(gd_sim) + cal.offset;
  const double d = m.d_mm * 1e-3;
  const double I = physics::inertial_number(gamma_dot, d, m.density_kg_m3, sigma_Pa);
  const std::string& e = h.effect;
  if (e == "capillary_cohesion") {
    // Mohr–Coulomb: τ = c + μσ, so τ/σ gains c/σ (catalogue A1, B8).
    const double c = capillary_cohesion_Pa(m, moisture_pct, h.wet_contact_share) *
                     physics::bridge_formation_fraction(gamma_dot, h.contact_time_k, h.formation_time_s);
    r += c / sigma_Pa;
  } else if (e == "bridge_lubrication") {
    r += physics::boyer_viscous_excess(h.eta_Pa_s * gamma_dot / sigma_Pa);  // J = η γ̇/σ (Boyer et al. 2011)
  } else if (e == "rate_dependent_friction") {
    constexpr double mu_0 = 0.5;  // the DEM's sliding friction (sim/materials/opalinski-2016-table2.toml)
    const double v = h.slip_speed_factor * gamma_dot * d;  // contact slip speed v = c_v γ̇ d (catalogue A3)
    const double mu =
        physics::rate_weakened_friction(v, mu_0, mu_0 - h.friction_drop, h.slip_speed_c_m_s, h.stribeck_exponent);
    r += m.bulk_per_contact_friction * (mu - mu_0);
  } else if (e == "rolling_resistance") {
    // μ_eff rises about linearly with μ_r for μ_r ≲ 0.15 (Estrada, Taboada & Radjaï 2008, PRE 78:021301) [K].
    r += 1.0 * h.mu_r;
  } else if (e == "grain_softening") {
    const double Tg = physics::gordon_taylor_Tg_C(moisture_pct / 100);
    r -= m.bulk_per_contact_friction * h.soft_friction_drop *
         physics::fermi_softened_fraction(temperature_C, Tg, h.soft_width_K);
  } else if (e == "inertial_rheology") {
    r += physics::jop_excess(I, h.mu2_minus_mus, h.I0);
  } else if (e == "cohesive_rheology") {
    // μ_eff = μ(I) + Δμ_c(Bo) g(I) with Δμ_c = c/σ and g fading with I (catalogue B8, working form).
    r += h.cohesion_Pa / sigma_Pa / (1 + (I / h.fade_I) * (I / h.fade_I));
  } else if (e == "moisture_loss") {
    r += m.ratio_per_moisture_pct * (moisture_pct - moisture_start_pct);
  } else if (e == "frictional_heating") {
    r -= h.dratio_dT_per_K * (temperature_C - m.ambient_C);
  }
  return r;
}

LogRecordingOptions noise_free_recording() {
  LogRecordingOptions clean;
  clean.force_noise_N = 0;
  clean.height_noise_mm = 0;
  clean.fill_scatter = 0;
  clean.height_scatter_mm = 0;
  clean.dilation_scatter = 0;
  clean.outlier_probability = 0;
  clean.quantise = false;
  clean.effect_noise = false;
  return clean;
}

RecordedLog record_log(const LogDesign& design, const Hidden& h, const Calibration& cal, const BedCurve& curve,
                       const profile::RigProfile& rig, std::uint64_t seed, const LogRecordingOptions& opt,
                       const MaterialConstants& m) {
  if (design.speeds_rpm.empty() || design.tare_speeds_rpm.empty() || design.repetitions < 1)
    throw std::invalid_argument("record_log: a design needs work speeds, tare speeds and a repetition");
  const auto& g = rig.geometry;
  const double area = reduction::annulus_area_m2(g);
  const double sigma = (g.plate_weight_N + design.added_load_N) / area;  // Eq. 1 with F_n = added load
  const double ri = g.inner_radius_mm * 1e-3, ro = g.outer_radius_mm * 1e-3;
  const double dt = 1 / opt.sample_rate_hz;
  const double ramp_rpm_per_s = rig.speed.max_rpm / std::max(0.1, rig.drive.accel_time_s);
  const double q_force = 2 * rig.tangential_force.nominal_value / 65536;  // 16-bit over ± the rated force
  const double q_height = rig.bed_height.nominal_value / 65536;
  const double d = m.d_mm * 1e-3;
  const double phi_ref = curve.solid_fraction_at(curve.min_rate_per_s());
  Rng rng(seed);
  // The effect's own randomness (the drift's random walk) draws from a stream of its own:
  // the instrument's draws differ between a noisy recording and the noise-free one the truth's
  // footprint is computed from (an outlier visit draws its size only when it happens), so on one
  // shared stream the case's logs would realise a different walk from the one its truth describes.
  Rng effect_rng(splitmix64(seed ^ 0xd71f7ULL));
  // The fills' dilation from rest draws from a stream of its own, so that adding it (22 Dec 2026)
  // left every other draw of the instrument where it was.
  Rng dilation_rng(splitmix64(seed ^ 0xd11a7ULL));

  RecordedLog out;
  auto& log = out.log;
  log.source = "generated";
  log.rig = rig.id;
  log.sample_rate_hz = opt.sample_rate_hz;
  log.material = opt.material;
  log.moisture_pct = design.moisture_pct;
  log.metadata = {{"format", "rheo-forcelog/1"},
                  {"rig", rig.id},
                  {"sample_rate_hz", forcelog::number_text(opt.sample_rate_hz)},
                  {"material", opt.material},
                  {"moisture_pct", forcelog::number_text(design.moisture_pct)},
                  {"particle_d50_um", forcelog::number_text(m.d_mm * 1000)},
                  {"speed_source", "setpoint"},
                  {"operator", "prove/make_case"},
                  {"notes", "added load " + forcelog::number_text(design.added_load_N) +
                                " N on the plate; bed height " + forcelog::number_text(design.bed_height_mm) + " mm"}};
  log.columns = {"t_s", "Fn_N", "Ft_N", "delta_mm", "n_rpm", "phase", "setpoint_rpm", "rep", "drive_freq_hz"};
  std::vector<std::string> freq, current, temp;

  // Sample-by-sample state.
  double t = 0, n_drive = 0, Ft = 0, Fn = design.added_load_N + seal_Fn_N, delta = design.bed_height_mm;
  double T = m.ambient_C, X = design.moisture_pct, drift_n = 0, drift_t = 0;
  double e_fn = 0, e_ft = 0, e_d = 0;
  double fill_scale = 1, delta_rest = design.bed_height_mm, t_fill = 0, fill_dilation = 1;
  const double drift_sign = h.drift_sign < 0 ? -1 : 1;
  rng.uniform();  // the draw the drift's sign once took here: every other case keeps its recordings
  constexpr double drift_walk_step_s = 60;
  double walk_knot_s = 0, walk_t_from = 0, walk_t_to = 0, walk_n_from = 0, walk_n_to = 0;
  const double ar = opt.noise_correlation, ar_innov = std::sqrt(1 - ar * ar);
  std::size_t row = 0;

  // τ of the sheared bed at the true cell speed and current bed height.
  auto bed_tau = [&](double n_true, double delta_mm) {
    const double gd_nominal = reduction::shear_rate_per_s(g, n_true, delta_mm);
    auto tau_at = [&](double gd) {
      double r = bed_ratio(h, cal, curve, m, gd, sigma, X, T, design.moisture_pct) * fill_scale;
      if (h.effect == "centrifugal_vibration") {
        // Vibration intensity Γ_v = A_v(2πf)²/g with f ∝ n: friction weakens ∝ n² (catalogue C16).
        r *= 1 - h.weakening_at_300rpm * (n_true / 300) * (n_true / 300);
      }
      if (h.effect == "wall_slip" && h.mu_w > 0) {
        // The bed slides on the sandpaper once τ reaches μ_w σ; clogging lowers μ_w with time (C13).
        const double mu_w = h.mu_w * (1 + h.mu_w_clog_rise * std::exp(-(t - t_fill) / h.clog_time_s));
        r = physics::soft_min(r, mu_w, 0.01);
      }
      return r * sigma;
    };
    if (h.effect == "shear_localisation" && h.band_width_mm > 0 && h.band_width_mm < delta_mm)
      return tau_at(gd_nominal * delta_mm / h.band_width_mm);  // γ̇_true = π d n / w_b (catalogue B9)
    if (h.effect == "radial_rate_variation") {
      // T = 2π ∫ τ(ω r/δ(r)) r² dr over R_i..R_o (catalogue C14), read through Eq. 3 as the uniform
      // τ = 3T/(2π(R_o³ − R_i³)); the gap tapers by taper_mm from R_i to R_o. Simpson, 16 panels.
      const double omega = 2 * std::numbers::pi * n_true / 60;
      const int panels = 16;
      double sum = 0;
      for (int k = 0; k <= panels; ++k) {
        const double r = ri + (ro - ri) * k / panels;
        const double delta_r = (delta_mm + h.taper_mm * (0.5 - (r - ri) / (ro - ri))) * 1e-3;
        const double w = (k == 0 || k == panels) ? 1 : (k % 2 ? 4 : 2);
        sum += w * tau_at(omega * r / delta_r) * r * r;
      }
      const double integral = sum * (ro - ri) / (3 * panels);
      return 3 * integral / (ro * ro * ro - ri * ri * ri);
    }
    return tau_at(gd_nominal);
  };

  auto seal_Ft = [&](double n, bool plate_on) {
    if (n < 0.05) return 0.0;
    double f = seal_Ft_N + seal_Ft_per_rpm_N * n;
    if (h.effect == "seal_friction") {
      // T_seal = r_s[F0 + μ_s K σ A_s][1 + (k_S − 1) e^{−(v/v_S)²}] (catalogue C12): the lateral
      // powder pressure on the seal acts only with the bed loaded; the Stribeck part always.
      const double stribeck = std::exp(-(n / h.seal_stribeck_rpm) * (n / h.seal_stribeck_rpm));
      f += h.seal_stribeck_N * stribeck;
      if (plate_on) f += h.seal_load_N_per_kPa * sigma / 1000 * (1 + 2 * stribeck);
    }
    return f;
  };

  auto emit = [&](forcelog::Phase phase, double duration_s, double setpoint, bool plate_on, int rep, double lump) {
    const auto rows = static_cast<std::size_t>(std::llround(duration_s * opt.sample_rate_hz));
    const double relax = 1 - std::exp(-dt / opt.settle_time_constant_s);
    const double fast_relax = 1 - std::exp(-dt / opt.load_time_constant_s);
    for (std::size_t i = 0; i < rows; ++i, ++row) {
      // Drive: the ramp generator moves the speed toward the setpoint at its acceleration.
      const double step = ramp_rpm_per_s * dt;
      n_drive = std::abs(setpoint - n_drive) <= step ? setpoint : n_drive + (setpoint > n_drive ? step : -step);
      double n_true = n_drive;
      if (h.effect == "motor_slip") {
        // Uncompensated slip: the rotor lags by a slip ∝ load torque, n = 60 f (1 − s)/p (C11).
        n_true = std::max(0.2 * n_drive, n_drive - h.slip_rpm_per_N * std::max(0.0, Ft));
      }
      double Ft_target = 0, Fn_target = seal_Fn_N, delta_target = delta_rest, tau = 0;
      double delta_relax = relax;
      if (plate_on) {
        Fn_target = design.added_load_N + seal_Fn_N;
        if (n_true > 0.05) {
          const double gd = reduction::shear_rate_per_s(g, n_true, delta);
          const double gd_sim = physics::rate_at_same_inertial_number(gd, curve.sigma_Pa, sigma);
          double phi = curve.solid_fraction_at(gd_sim);
          if (h.effect == "dilatancy") {
            // φ = φ_c − Δφ I beyond the DEM's own; the LVDT follows strain, δ(γ) → δ_c over γ_c (B10).
            phi -= h.dphi_dI * physics::inertial_number(gd, d, m.density_kg_m3, sigma);
            delta_relax = 1 - std::exp(-gd * dt / h.transient_strain);
          }
          delta_target = delta_rest * fill_dilation * phi_ref / phi;
          if (h.effect == "rolling_resistance") delta_target *= 1 + 0.2 * h.mu_r;  // looser sheared packing [E]
          tau = bed_tau(n_true, delta);
          if (h.effect == "dilatancy") {
            // Taylor's energy balance while the bed dilates: τ/σ = μ + (1/δ) dδ/dγ.
            tau += sigma * (delta_target - delta) / (h.transient_strain * delta);
          }
          Ft_target = plant::Ft_for_tau(g, tau) * lump + seal_Ft(n_true, true);
        }
      } else {
        Ft_target = seal_Ft(n_true, false);
      }
      Ft += (Ft_target - Ft) * (plate_on ? relax : fast_relax);
      Fn += (Fn_target - Fn) * fast_relax;
      delta += (delta_target - delta) * delta_relax;

      // Heat: C dT/dt = τ A (π d n) − h (T − T_amb), the shear power P = T ω (catalogue C18).
      const double power = plate_on ? tau * area * std::numbers::pi * g.mean_diameter_mm * 1e-3 * n_true / 60 : 0;
      T += dt * (power - m.heat_loss_W_K * (T - m.ambient_C)) / m.heat_capacity_J_K;
      if (h.effect == "moisture_loss") {
        X = physics::lewis_dried(X, h.moisture_eq_pct,
                                 h.drying_rate_per_s * physics::arrhenius_factor(T, m.ambient_C, 40e3), dt);
      }
      if (h.effect == "load_cell_drift") {
        // Zero drift: a trend plus a random walk, each cell its own (catalogue C15: creep and the
        // zero's temperature coefficient, both slow). The walk takes a step per minute and is
        // interpolated between, since a thermal zero wanders over minutes, not from sample to sample.
        const double t_now = static_cast<double>(row) * dt;
        while (t_now >= walk_knot_s + drift_walk_step_s) {
          walk_knot_s += drift_walk_step_s;
          walk_t_from = walk_t_to, walk_n_from = walk_n_to;
          const double step_sd = h.drift_walk_N_per_sqrt_h * std::sqrt(drift_walk_step_s / 3600);
          walk_t_to += step_sd * effect_rng.normal();
          walk_n_to += step_sd * effect_rng.normal();
        }
        const double w = (t_now - walk_knot_s) / drift_walk_step_s;
        drift_t = drift_sign * h.drift_N_per_h * t_now / 3600 + walk_t_from + w * (walk_t_to - walk_t_from);
        drift_n = 0.5 * drift_sign * h.drift_N_per_h * t_now / 3600 + walk_n_from + w * (walk_n_to - walk_n_from);
      }
      // AR(1)-coloured transducer noise.
      e_fn = ar * e_fn + ar_innov * opt.force_noise_N * rng.normal();
      e_ft = ar * e_ft + ar_innov * opt.force_noise_N * rng.normal();
      e_d = ar * e_d + ar_innov * opt.height_noise_mm * rng.normal();
      double extra_ft_sd = 0;
      if (plate_on && n_true > 0.05) {
        if (h.effect == "centrifugal_vibration")
          extra_ft_sd = std::min(0.02, 0.02 * h.weakening_at_300rpm / 0.03 * std::pow(n_true / 300, 2));
        if (h.effect == "rate_dependent_friction") {
          const double v = h.slip_speed_factor * reduction::shear_rate_per_s(g, n_true, delta) * d;
          if (v < h.slip_speed_c_m_s) extra_ft_sd = std::min(0.02, 0.15 * h.friction_drop);  // stick–slip below v_c
        }
        if (h.effect == "wall_slip") extra_ft_sd = 0.012;
      }
      if (!opt.effect_noise) extra_ft_sd = 0;  // the draw below is kept, so the streams stay aligned
      double Fn_read = Fn + drift_n + e_fn, Ft_read = Ft + drift_t + e_ft + extra_ft_sd * rng.normal();
      double delta_read = delta + e_d;
      if (opt.quantise) {
        Fn_read = std::round(Fn_read / q_force) * q_force;
        Ft_read = std::round(Ft_read / q_force) * q_force;
        delta_read = std::round(delta_read / q_height) * q_height;
      }
      t = static_cast<double>(row) * dt;
      log.t_s.push_back(forcelog::recorded_value(t, 3));
      log.Fn_N.push_back(forcelog::recorded_value(Fn_read, 4));
      log.Ft_N.push_back(forcelog::recorded_value(Ft_read, 4));
      log.delta_mm.push_back(forcelog::recorded_value(delta_read, 4));
      log.n_rpm.push_back(forcelog::recorded_value(n_drive, 2));
      log.phase.push_back(phase);
      log.setpoint_rpm.push_back(setpoint);
      log.rep.push_back(rep);
      // Inverter output frequency for the commanded speed, f = p n i / 60 (lecom-protocol.md §5).
      freq.push_back(recorded_text(rig.drive.motor_pole_pairs * n_drive * rig.drive.gear_ratio / 60.0, 2));
      if (design.current_channel) {
        // Current = magnetising part + a part ∝ motor torque T = F_t L/(i η_G), η_G = 0.8 [E].
        const double motor_torque = std::max(0.0, Ft) * g.moment_arm_mm * 1e-3 / (rig.drive.gear_ratio * 0.8);
        const double amps = n_drive > 0.05 ? 0.55 + 2.0 * motor_torque + 0.004 * rng.normal() : 0.0;
        current.push_back(recorded_text(amps, 3));
      }
      if (design.temp_channel) temp.push_back(recorded_text(T + 0.03 * rng.normal(), 2));
      out.max_temperature_C = std::max(out.max_temperature_C, T);
    }
  };

  using forcelog::Phase;
  for (int rep = 1; rep <= design.repetitions; ++rep) {
    // A fresh fill: bed preparation scatters the level and the height (held to ±0.1 mm).
    fill_scale = 1 + opt.fill_scatter * rng.normal();
    delta_rest = design.bed_height_mm + std::clamp(opt.height_scatter_mm * rng.normal(), -0.09, 0.09);
    delta = delta_rest;
    fill_dilation = 1 + opt.dilation_shift + opt.dilation_scatter * dilation_rng.normal();
    X = design.moisture_pct;
    T = m.ambient_C;
    t_fill = t;
    emit(Phase::idle, 5, 0, true, rep, 1);
    for (double rpm : design.speeds_rpm) {
      double lump = 1;
      if (rng.uniform() < opt.outlier_probability) {
        lump = 1 + 0.04 + 0.04 * rng.uniform();  // a lump or a clogged patch for one visit
        out.outlier_visits.push_back("rep " + std::to_string(rep) + " " + forcelog::number_text(rpm) + " rpm");
      }
      emit(Phase::idle, 3, rpm, true, rep, lump);
      emit(Phase::work, design.work_dwell_s, rpm, true, rep, lump);
    }
    emit(Phase::idle, 3, 0, true, rep, 1);
    emit(Phase::idle, 10, 0, false, rep, 1);  // the plate is lifted
    for (double rpm : design.tare_speeds_rpm) {
      emit(Phase::idle, 3, rpm, false, rep, 1);
      emit(Phase::tare, design.tare_dwell_s, rpm, false, rep, 1);
    }
    emit(Phase::idle, 3, 0, false, rep, 1);
    if (rep < design.repetitions) emit(Phase::idle, 10, 0, false, rep, 1);  // emptied and refilled
  }
  out.moisture_after_pct = X;
  if (design.moisture_after) log.metadata.emplace_back("moisture_after_pct", recorded_text(X, 1));
  log.extra.emplace_back("drive_freq_hz", std::move(freq));
  if (design.current_channel) {
    log.columns.push_back("drive_current_a");
    log.extra.emplace_back("drive_current_a", std::move(current));
  }
  if (design.temp_channel) {
    log.columns.push_back("temp_c");
    log.extra.emplace_back("temp_c", std::move(temp));
  }
  return out;
}

}  // namespace rheo::prove
