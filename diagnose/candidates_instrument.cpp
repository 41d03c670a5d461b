// Instrument candidates (physics catalogue §C): what the rig adds to, or hides from, the bed.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "diagnose/described_candidate.hpp"
#include "diagnose/tares.hpp"

namespace rheo::diagnose {
namespace {

bool has_temperature(const VisitColumns& v) { return v.channels.contains("temp_c"); }
bool has_down_leg(const VisitColumns& v) { return std::find(v.leg.begin(), v.leg.end(), 1) != v.leg.end(); }

CandidatePtr motor_slip() {
  return make_candidate({
      .id = "motor_slip",
      .entry = "C11",
      .signature = "the rate axis compressed where the torque is high and the speed low: the rotor lags the field",
      .separating = "an encoder or a strobe on the cell, or the inverter current as a torque proxy",
      .plan = "none",
      .variants =
          [](const VisitColumns&) {
            return std::vector<Variant>{{"slip ∝ torque", {{"slip_rpm_per_N", "rpm/N", 1e-3, 3.0, true}}}};
          },
      .cannot_constrain = {},
      // Slip grows as torque over speed, a band rescales every rate alike: their shapes differ by
      // physics (the torque is recorded as F_t), so neither is the other's look-alike.
      .look_alikes = {},
      .apply =
          [](const VisitColumns& v, const Baseline&, std::size_t, std::span<const double> th, Prediction& p) {
            // n = n_set − s(T): slip roughly fixed in rpm at a given torque, T ∝ F_t (catalogue C11).
            for (std::size_t i = 0; i < v.size(); ++i) {
              const double n = std::max(v.n_rpm[i], 1e-3);
              p.speed_factor[i] *= std::max(0.05, 1.0 - th[0] * std::max(v.Ft_N[i], 0.0) / n);
            }
          },
      .describe =
          [](std::size_t, std::span<const double> th, std::span<const double> hw) {
            return "the cell turning slower than recorded by " + with_error(th[0], hw[0], "rpm per N of F_t");
          },
  });
}

CandidatePtr seal_friction() {
  return make_candidate({
      .id = "seal_friction",
      .entry = "C12",
      .signature =
          "a Stribeck step in speed n left by the seal: its load part (μ_s K σ A_s) is never in a lifted-plate "
          "tare, and its speed part is missed where the tare was interpolated between speeds",
      .separating = "two bed heights (a seal follows n, bulk friction γ̇), a lifted-plate tare at every speed, a "
                    "reference powder",
      .plan = "bed_heights",
      .variants =
          [](const VisitColumns&) {
            return std::vector<Variant>{
                {"load part", {{"seal_load_step", "", -0.3, 0.3, false}, {"seal_speed_rpm", "rpm", 2, 300, true}}},
                {"load part and interpolated tare",
                 {{"seal_load_step", "", -0.3, 0.3, false},
                  {"seal_speed_rpm", "rpm", 2, 300, true},
                  {"seal_excess_N", "N", -3, 3, false}}}};
          },
      .cannot_constrain = {},
      .look_alikes =
          [](const VisitColumns& v) {
            return one_bed_height(v) ? std::vector<std::string>{"rate_dependent_friction"} : std::vector<std::string>{};
          },
      .apply =
          [](const VisitColumns& v, const Baseline&, std::size_t variant, std::span<const double> th, Prediction& p) {
            // T_seal = r_s [F_0 + μ_s K σ A_s][1 + (k_S − 1) exp(−(v/v_S)²)] + c_v v (catalogue C12). The load
            // part over σ is a step of τ/σ in n; the F_0 part is tared, but only exactly where the tare was
            // taken: between tares its Stribeck curvature is left (the viscous term is linear and interpolates
            // exactly), as a shear stress (Eq. 3) over σ.
            auto stribeck = [&](double n) { return std::exp(-(n / th[1]) * (n / th[1])); };
            for (std::size_t i = 0; i < v.size(); ++i) {
              const double n = v.setpoint_rpm[i];
              p.delta[i] += th[0] * stribeck(n);
              if (variant == 0) continue;
              const double lo = v.tare_lower_rpm[i], hi = v.tare_upper_rpm[i];
              if (hi - lo <= 1e-6) continue;
              const double interp = stribeck(lo) + (stribeck(hi) - stribeck(lo)) * (n - lo) / (hi - lo);
              p.delta[i] += v.torque_factor_Pa_per_N * th[2] * (stribeck(n) - interp) / v.sigma_Pa[i];
            }
          },
      .describe =
          [](std::size_t variant, std::span<const double> th, std::span<const double> hw) {
            std::string s = "a seal adding " + with_error(th[0], hw[0], "") + " to τ/σ at rest, fading over " +
                            with_error(th[1], hw[1], "rpm");
            if (variant == 1) s += ", and " + with_error(th[2], hw[2], "N") + " of seal friction between the tares";
            return s;
          },
  });
}

CandidatePtr wall_slip() {
  return make_candidate({
      .id = "wall_slip",
      .entry = "C13",
      .signature = "τ/σ stopping at a plateau where the bed slides on the sandpaper instead of shearing",
      .separating = "two bed heights (the Mooney slope against 1/δ), or a coarser grit",
      .plan = "bed_heights",
      .variants =
          [](const VisitColumns&) {
            // The cap may sit below the whole simulated range (a wall much smoother than the bulk:
            // the recorded curve flat), down by that range again. Clogging by moist fines lowers
            // μ_w with time (C13); here as μ_w (1 + r/(1 + t/t_c)), t from the fill's first visit
            // (a fresh fill meets the paper anew) or from the log's, the form the catalogue leaves
            // open [E].
            const ParameterSpec cap{"cap_fraction", "", -1.0, 1.0, false};
            const ParameterSpec rise{"clog_rise", "", 0.0, 0.5, false};
            const ParameterSpec time{"clog_time_s", "s", 100, 1e4, true};
            return std::vector<Variant>{{"cap", {cap}},
                                        {"clogging each fill", {cap, rise, time}},
                                        {"clogging over the log", {cap, rise, time}}};
          },
      .cannot_constrain = {},
      .look_alikes =
          [](const VisitColumns& v) {
            return one_bed_height(v) ? std::vector<std::string>{"rate_dependent_friction"} : std::vector<std::string>{};
          },
      .apply =
          [](const VisitColumns& v, const Baseline& b, std::size_t variant, std::span<const double> th, Prediction& p) {
            // τ capped at μ_w σ (catalogue C13): here the cap sits a fraction of the way up the simulated
            // range of the visits, so that its scale follows the calibration.
            double lo = 1e300, hi = -1e300;
            for (std::size_t i = 0; i < v.size(); ++i) {
              const double s = b.ratio_at(i, v.gamma_dot_per_s[i]);
              lo = std::min(lo, s);
              hi = std::max(hi, s);
            }
            const double cap = lo + th[0] * (hi - lo);
            if (variant == 0) {
              for (std::size_t i = 0; i < v.size(); ++i) p.cap[i] = std::min(p.cap[i], cap);
              return;
            }
            // The clock starts at the first visit of each fill, or of each log.
            std::map<int, double> start;
            for (std::size_t i = 0; i < v.size(); ++i) {
              const int key = variant == 1 ? v.fill[i] : v.log[i];
              auto [it, fresh] = start.try_emplace(key, v.elapsed_s[i]);
              if (!fresh) it->second = std::min(it->second, v.elapsed_s[i]);
            }
            for (std::size_t i = 0; i < v.size(); ++i) {
              const double t = v.elapsed_s[i] - start[variant == 1 ? v.fill[i] : v.log[i]];
              p.cap[i] = std::min(p.cap[i], cap * (1 + th[1] / (1 + t / th[2])));
            }
          },
      .describe =
          [](std::size_t variant, std::span<const double> th, std::span<const double> hw) {
            std::string text = "τ/σ capped at " + with_error(th[0] * 100, hw[0] * 100, "%") +
                               " of the way up the simulated curve (slip at the wall)";
            if (variant > 0 && th.size() == 3)
              text += ", the cap " + with_error(th[1] * 100, hw.size() > 1 ? hw[1] * 100 : 0.0, "%") +
                      " higher at the start of each " + (variant == 1 ? "fill" : "log") + " and clogging down over " +
                      with_error(th[2], hw.size() > 2 ? hw[2] : 0.0, "s");
            return text;
          },
  });
}

CandidatePtr radial_rate_variation() {
  return make_candidate({
      .id = "radial_rate_variation",
      .entry = "C14",
      .signature = "sharp features of the curve smeared over ±7 % in rate: γ̇ = ωr/δ across the annulus, torque "
                   "weighted by r²",
      .separating = "a narrower annulus",
      .plan = "none",
      .variants =
          [](const VisitColumns&) {
            return std::vector<Variant>{{"annulus", {}}};
          },
      .cannot_constrain = {},
      .look_alikes = {},
      .apply =
          [](const VisitColumns& v, const Baseline& b, std::size_t, std::span<const double>, Prediction& p) {
            // T = 2π ∫ τ(ωr/δ) r² dr over R_i..R_o (catalogue C14), by 8-point Gauss–Legendre quadrature.
            static constexpr double x[] = {-0.9602898565, -0.7966664774, -0.5255324099, -0.1834346425,
                                           0.1834346425,  0.5255324099,  0.7966664774,  0.9602898565};
            static constexpr double w[] = {0.1012285363, 0.2223810345, 0.3137066459, 0.3626837834,
                                           0.3626837834, 0.3137066459, 0.2223810345, 0.1012285363};
            const double ri = v.inner_radius_mm, ro = v.outer_radius_mm, rm = v.mean_radius_mm;
            p.sim.assign(v.size(), 0.0);
            p.sim_given = true;
            for (std::size_t i = 0; i < v.size(); ++i) {
              double num = 0, den = 0;
              for (int k = 0; k < 8; ++k) {
                const double r = 0.5 * (ro + ri) + 0.5 * (ro - ri) * x[k];
                num +=
                    w[k] * r * r * b.ratio_at(i, v.gamma_dot_per_s[i] * p.rate_factor[i] * p.speed_factor[i] * r / rm);
                den += w[k] * r * r;
              }
              p.sim[i] = num / den;
            }
          },
      .describe =
          [](std::size_t, std::span<const double>, std::span<const double>) {
            return std::string("the radial spread of the rate over the annulus (no free parameter)");
          },
  });
}

CandidatePtr load_cell_drift() {
  return make_candidate({
      .id = "load_cell_drift",
      .entry = "C15",
      .signature = "a trend with the time between a visit and its tare, the same at every speed",
      .separating = "a zero reading before and after, a repeated reference speed, and a randomised speed order",
      .plan = "repeat_reference",
      // The tares bound it: fills tared at the same speeds read how far the zero moved between
      // them, so a drift faster than that is ruled out, and does not stand in for a law of the
      // bed whose pattern it shares (c/σ when each load has its own log and the gaps repeat).
      .variants =
          [](const VisitColumns& v) {
            double bound = 3;
            if (const auto shift = zero_shift_between_fills(v)) bound = std::min(bound, shift->rate_bound_N_per_h);
            return std::vector<Variant>{{"linear zero drift", {{"drift_N_per_h", "N/h", -bound, bound, false}}}};
          },
      .cannot_constrain = [](const VisitColumns& v) -> std::optional<std::string> {
        const auto [lo, hi] = std::minmax_element(v.tare_gap_s.begin(), v.tare_gap_s.end());
        if (*hi - *lo < 30)
          return "every visit was recorded equally long before or after its tare, so a zero drift is a constant "
                 "that the calibration absorbs";
        return std::nullopt;
      },
      .look_alikes = {},
      .apply =
          [](const VisitColumns& v, const Baseline&, std::size_t, std::span<const double> th, Prediction& p) {
            // F_meas = F + Z_0 + z_1 t (catalogue C15): the tare cancels Z_0 and the drift up to its own time.
            for (std::size_t i = 0; i < v.size(); ++i)
              p.delta[i] += v.torque_factor_Pa_per_N * th[0] * v.tare_gap_s[i] / 3600.0 / v.sigma_Pa[i];
          },
      .describe =
          [](std::size_t, std::span<const double> th, std::span<const double> hw) {
            return "the tangential load cell's zero drifting by " + with_error(th[0], hw[0], "N/h");
          },
  });
}

CandidatePtr centrifugal_vibration() {
  return make_candidate({
      .id = "centrifugal_vibration",
      .entry = "C16",
      .signature = "a change of τ/σ with n², not with γ̇ or σ",
      .separating = "two bed heights (n and γ̇ then part), an accelerometer or the force spectrum",
      .plan = "bed_heights",
      .variants =
          [](const VisitColumns&) {
            return std::vector<Variant>{{"∝ n²", {{"change_at_300_rpm", "", -0.3, 0.3, false}}}};
          },
      .cannot_constrain = {},
      .look_alikes =
          [](const VisitColumns& v) {
            // n ∝ γ̇ at one bed height; a normal-stress series still parts n² (σ-independent) from
            // the inertial and viscous numbers, but not from a σ-independent frictional step.
            if (!one_bed_height(v)) return std::vector<std::string>{};
            if (!one_normal_stress(v)) return std::vector<std::string>{"rate_dependent_friction"};
            return std::vector<std::string>{"rate_dependent_friction", "inertial_rheology", "bridge_lubrication"};
          },
      .apply =
          [](const VisitColumns& v, const Baseline&, std::size_t, std::span<const double> th, Prediction& p) {
            // Centrifugal pressure ρ_b ω² (R_o² − R_i²)/2 and vibration intensity both grow as n² (catalogue C16).
            for (std::size_t i = 0; i < v.size(); ++i) {
              const double x = v.n_rpm[i] / 300.0;
              p.delta[i] += th[0] * x * x;
            }
          },
      .describe =
          [](std::size_t, std::span<const double> th, std::span<const double> hw) {
            return "τ/σ changing by " + with_error(th[0], hw[0], "") + " at 300 rpm, as n²";
          },
  });
}

CandidatePtr moisture_loss() {
  return make_candidate({
      .id = "moisture_loss",
      .entry = "C17",
      .signature = "a trend with the run's elapsed time whatever the speed, and moisture lower after the run",
      .separating = "weighing or oven-drying before and after, a repeated reference speed, a randomised order",
      .plan = "repeat_reference",
      .variants =
          [](const VisitColumns&) {
            return std::vector<Variant>{
                {"Lewis drying", {{"ratio_change", "", -0.3, 0.3, false}, {"drying_time_s", "s", 300, 1e5, true}}}};
          },
      .cannot_constrain = {},
      .look_alikes =
          [](const VisitColumns& v) {
            return has_temperature(v) || has_down_leg(v) ? std::vector<std::string>{}
                                                         : std::vector<std::string>{"frictional_heating"};
          },
      .apply =
          [](const VisitColumns& v, const Baseline&, std::size_t, std::span<const double> th, Prediction& p) {
            // Lewis: dX/dt = −k_d (X − X_e), so X − X_0 ∝ −(1 − e^(−t/τ_d)) (catalogue C17).
            for (std::size_t i = 0; i < v.size(); ++i) p.delta[i] -= th[0] * (1.0 - std::exp(-v.elapsed_s[i] / th[1]));
          },
      .describe =
          [](std::size_t, std::span<const double> th, std::span<const double> hw) {
            return "τ/σ " + std::string(th[0] >= 0 ? "falling" : "rising") + " by " +
                   with_error(std::abs(th[0]), hw[0], "") + " as the bed dries over " + with_error(th[1], hw[1], "s");
          },
  });
}

CandidatePtr frictional_heating() {
  return make_candidate({
      .id = "frictional_heating",
      .entry = "C18",
      .signature = "τ/σ changing with the band's temperature, which follows the shear power τγ̇ with a lag",
      .separating = "a thermocouple in the bed, a varied dwell, interleaved slow and fast speeds",
      .plan = "temperature",
      .variants =
          [](const VisitColumns& v) {
            if (has_temperature(v))
              return std::vector<Variant>{{"recorded temperature", {{"ratio_per_K", "1/K", -0.05, 0.05, false}}}};
            return std::vector<Variant>{
                {"power with a lag",
                 {{"ratio_change", "", -0.3, 0.3, false}, {"thermal_time_s", "s", 30, 3000, true}}}};
          },
      .cannot_constrain = {},
      // Without a thermometer, heating that follows the power and drying that follows the clock part
      // only where the speeds go down again (an up-down sweep); and a band warming past the grains'
      // glass transition softens them (catalogue A5: "a threshold at T ≈ Tg(X) that moves with X and
      // with heating", C18), which no record without the band's temperature tells from heating.
      .look_alikes =
          [](const VisitColumns& v) {
            std::vector<std::string> alike;
            if (!has_temperature(v) && !has_down_leg(v)) alike.push_back("moisture_loss");
            if (!has_temperature(v)) alike.push_back("grain_softening");
            return alike;
          },
      .apply =
          [](const VisitColumns& v, const Baseline&, std::size_t, std::span<const double> th, Prediction& p) {
            if (has_temperature(v)) {
              const auto& T = v.channels.at("temp_c");
              std::map<int, double> coolest;
              for (std::size_t i = 0; i < v.size(); ++i) {
                auto [it, fresh] = coolest.try_emplace(v.log[i], T[i]);
                if (!fresh) it->second = std::min(it->second, T[i]);
              }
              for (std::size_t i = 0; i < v.size(); ++i) p.delta[i] += th[0] * (T[i] - coolest[v.log[i]]);
              return;
            }
            // First-order heating of the band, dT/dt = (P − T)/τ_th with P ∝ τγ̇ (catalogue C18), in
            // units of the largest power recorded; visits taken in time order within each log.
            double pmax = 0;
            for (std::size_t i = 0; i < v.size(); ++i) pmax = std::max(pmax, v.tau_Pa[i] * v.gamma_dot_per_s[i]);
            std::vector<std::size_t> order(v.size());
            for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
            std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) {
              return v.log[a] != v.log[c] ? v.log[a] < v.log[c] : v.elapsed_s[a] < v.elapsed_s[c];
            });
            double T = 0, t_prev = 0;
            int log = -1;
            for (std::size_t i : order) {
              if (v.log[i] != log) {
                log = v.log[i];
                T = 0;
                t_prev = 0;
              }
              const double P = v.tau_Pa[i] * v.gamma_dot_per_s[i] / std::max(pmax, 1e-12);
              const double k = std::exp(-(v.elapsed_s[i] - t_prev) / th[1]);
              T = T * k + P * (1 - k);
              t_prev = v.elapsed_s[i];
              p.delta[i] -= th[0] * T;
            }
          },
      .describe =
          [](std::size_t variant, std::span<const double> th, std::span<const double> hw) {
            if (variant == 0 && hw.size() == 1) return "τ/σ changing by " + with_error(th[0], hw[0], "per K");
            return "τ/σ " + std::string(th[0] >= 0 ? "falling" : "rising") + " by up to " +
                   with_error(std::abs(th[0]), hw[0], "") + " as the band heats, time constant " +
                   with_error(th[1], hw.size() > 1 ? hw[1] : 0.0, "s");
          },
  });
}

}  // namespace

void add_instrument_candidates(std::vector<CandidatePtr>& to) {
  to.push_back(motor_slip());
  to.push_back(seal_friction());
  to.push_back(wall_slip());
  to.push_back(radial_rate_variation());
  to.push_back(load_cell_drift());
  to.push_back(centrifugal_vibration());
  to.push_back(moisture_loss());
  to.push_back(frictional_heating());
}

}  // namespace rheo::diagnose
