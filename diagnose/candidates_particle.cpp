// Particle-scale candidates (physics catalogue §A): what the contact law of the simulation may
// lack. Each is the curve-level form of its mechanism, fitted on the calibrated baseline.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "diagnose/described_candidate.hpp"

namespace rheo::diagnose {
namespace {

bool moisture_varies(const VisitColumns& v) { return distinct(v.moisture_pct).size() >= 2; }

double max_moisture(const VisitColumns& v) {
  double m = 0;
  for (double x : v.moisture_pct)
    if (std::isfinite(x)) m = std::max(m, x);
  return m;
}

// Cohesion grows with the water that forms bridges; across a moisture series the simplest
// statement is c ∝ X (catalogue A1: bridge volume ∝ X − X_b, with X_b unknown here).
double moisture_weight(const VisitColumns& v, std::size_t i) {
  if (!moisture_varies(v)) return 1.0;
  const double x = v.moisture_pct[i];
  return std::isfinite(x) ? x / max_moisture(v) : 1.0;
}

CandidatePtr capillary_cohesion() {
  return make_candidate({
      .id = "capillary_cohesion",
      .entry = "A1",
      .signature = "an excess of τ/σ that falls as 1/σ (τ = c + μσ), grows with moisture, and is lost above a rate "
                   "where bridges have no time to form",
      .separating = "a normal-stress series at fixed shear rate and moisture (the excess must scale as 1/σ)",
      .plan = "sigma_series",
      .variants =
          [](const VisitColumns& v) {
            const auto r = rate_range(v);
            return std::vector<Variant>{{"static", {{"cohesion_Pa", "Pa", 1, 5000, true}}},
                                        {"lost above a rate",
                                         {{"cohesion_Pa", "Pa", 1, 5000, true},
                                          {"gamma_star_per_s", "1/s", r.low_per_s * 0.7, r.high_per_s * 1.5, true}}},
                                        {"lost gradually with rate",
                                         {{"cohesion_Pa", "Pa", 1, 5000, true},
                                          {"gamma_star_per_s", "1/s", r.low_per_s * 0.3, r.high_per_s * 3, true}}}};
          },
      .cannot_constrain = {},
      .look_alikes =
          [](const VisitColumns& v) {
            return one_normal_stress(v) ? std::vector<std::string>{"rate_dependent_friction", "cohesive_rheology"}
                                        : std::vector<std::string>{};
          },
      .apply =
          [](const VisitColumns& v, const Baseline&, std::size_t variant, std::span<const double> th, Prediction& p) {
            for (std::size_t i = 0; i < v.size(); ++i) {
              // Mohr–Coulomb with cohesion: Δ(τ/σ) = c/σ (catalogue A1, B8); rate-limited formation
              // loses it sigmoidally above γ̇* (catalogue A1, "our model").
              // Sharp (exponent 4) or gradual (exponent 1: bridges that need a time ∝ 1/γ̇ to form).
              double loss = 1.0;
              if (variant == 1) loss = 1.0 / (1.0 + std::pow(v.gamma_dot_per_s[i] / th[1], 4.0));
              if (variant == 2) loss = 1.0 / (1.0 + v.gamma_dot_per_s[i] / th[1]);
              p.delta[i] += th[0] * moisture_weight(v, i) / v.sigma_Pa[i] * loss;
            }
          },
      .describe =
          [](std::size_t variant, std::span<const double> th, std::span<const double> hw) {
            std::string s = "cohesion " + with_error(th[0], hw[0], "Pa");
            if (variant == 1) s += ", lost above γ̇* = " + with_error(th[1], hw[1], "1/s");
            if (variant == 2) s += ", halved at γ̇* = " + with_error(th[1], hw[1], "1/s");
            return s;
          },
  });
}

CandidatePtr bridge_lubrication() {
  return make_candidate({
      .id = "bridge_lubrication",
      .entry = "A2",
      .signature = "τ/σ rising linearly with the viscous number J ∝ ηγ̇/σ (velocity strengthening)",
      .separating = "a normal-stress series (the rise must collapse on γ̇/σ, not on the inertial number γ̇/√σ) and a "
                    "second temperature",
      .plan = "sigma_series",
      .variants =
          [](const VisitColumns&) {
            return std::vector<Variant>{
                {"linear in J", {{"viscous_coefficient_Pa_s", "Pa s", 1e-3, 50, true}}},
                {"saturating in J",
                 {{"viscous_coefficient_Pa_s", "Pa s", 1e-3, 50, true}, {"friction_rise", "", 0.005, 0.6, true}}},
                // At small J Boyer's law is led by its 2.5 φ_m √J term, and by the linear one nearer
                // J_0: a power of J between the two, its exponent free.
                {"a power of J", {{"rise_at_fastest", "", 1e-4, 0.6, true}, {"J_exponent", "", 0.3, 1.2, false}}}};
          },
      .cannot_constrain = {},
      .look_alikes =
          [](const VisitColumns& v) {
            return one_normal_stress(v) ? std::vector<std::string>{"inertial_rheology"} : std::vector<std::string>{};
          },
      .apply =
          [](const VisitColumns& v, const Baseline&, std::size_t variant, std::span<const double> th, Prediction& p) {
            // μ(J) ≈ μ_1 + k J at small J (Boyer, Guazzelli & Pouliquen 2011), J = ηγ̇/σ: Δ = β γ̇/σ, β = k η;
            // saturating: Δ = Δμ x/(1 + x), x = β γ̇/(σ Δμ) (Boyer's (μ_2 − μ_1)/(1 + J_0/J) term).
            // A power: Δ = Δ_max (J/J_max)^p, J_max the fastest visit's (η unknown, so J is γ̇/σ up to it).
            if (variant == 2) {
              double j_max = 0;
              for (std::size_t i = 0; i < v.size(); ++i) j_max = std::max(j_max, v.gamma_dot_per_s[i] / v.sigma_Pa[i]);
              for (std::size_t i = 0; i < v.size(); ++i)
                if (j_max > 0) p.delta[i] += th[0] * std::pow(v.gamma_dot_per_s[i] / v.sigma_Pa[i] / j_max, th[1]);
              return;
            }
            for (std::size_t i = 0; i < v.size(); ++i) {
              const double x = th[0] * v.gamma_dot_per_s[i] / v.sigma_Pa[i];
              p.delta[i] += variant == 0 ? x : th[1] * (x / th[1]) / (1 + x / th[1]);
            }
          },
      .describe =
          [](std::size_t variant, std::span<const double> th, std::span<const double> hw) {
            if (variant == 2)
              return "τ/σ rising as J^" + with_error(th[1], hw[1], "") + ", by " + with_error(th[0], hw[0], "") +
                     " at the fastest visit";
            // Boyer's small-J slope (μ_2 − μ_1)/J_0 = 0.38/0.005 = 76 turns β into a viscosity.
            return "viscous stress " + with_error(th[0], hw[0], "Pa s") + " × γ̇ (an interstitial viscosity of about " +
                   with_error(th[0] / 76.0, hw[0] / 76.0, "Pa s") + " by Boyer's μ(J))";
          },
  });
}

CandidatePtr rate_dependent_friction() {
  return make_candidate({
      .id = "rate_dependent_friction",
      .entry = "A3",
      .signature = "a step in τ/σ at a fixed γ̇ d, the same size at every normal stress",
      .separating = "a normal-stress series (the step must not change size) or a second sieve fraction (it must move "
                    "with γ̇ d)",
      .plan = "sigma_series",
      .variants =
          [](const VisitColumns& v) {
            const auto r = rate_range(v);
            return std::vector<Variant>{{"Stribeck",
                                         {{"friction_drop", "", -0.5, 0.5, false},
                                          {"gamma_c_per_s", "1/s", r.low_per_s * 0.7, r.high_per_s * 1.5, true}}}};
          },
      .cannot_constrain = {},
      .look_alikes =
          [](const VisitColumns& v) {
            std::vector<std::string> alike;
            if (one_normal_stress(v)) alike = {"capillary_cohesion", "cohesive_rheology"};
            if (one_bed_height(v)) alike.push_back("centrifugal_vibration");
            if (one_bed_height(v) && one_normal_stress(v)) alike.push_back("seal_friction");
            return alike;
          },
      .apply =
          [](const VisitColumns& v, const Baseline&, std::size_t, std::span<const double> th, Prediction& p) {
            // Stribeck: μ(v) = μ_k + (μ_s − μ_k) exp(−(v/v_S)²) with the slip speed v ∝ γ̇ d (catalogue A3).
            for (std::size_t i = 0; i < v.size(); ++i) {
              const double x = v.gamma_dot_per_s[i] / th[1];
              p.delta[i] += th[0] * (std::exp(-x * x) - 1.0);
            }
          },
      .describe =
          [](std::size_t, std::span<const double> th, std::span<const double> hw) {
            return fmt::format("{} of τ/σ by {} above γ̇_c = {}", th[0] >= 0 ? "a fall" : "a rise",
                               with_error(std::abs(th[0]), hw[0], ""), with_error(th[1], hw[1], "1/s"));
          },
  });
}

CandidatePtr rolling_resistance() {
  return make_candidate({
      .id = "rolling_resistance",
      .entry = "A4",
      .signature = "a higher plateau of τ/σ and a taller bed, the same at every rate",
      .separating = "the bed height against the simulated solid fraction, or the angle of repose",
      .plan = "none",
      .variants = [](const VisitColumns&) { return std::vector<Variant>{}; },
      .cannot_constrain = [](const VisitColumns&) -> std::optional<std::string> {
        return "rolling resistance raises τ/σ at every rate alike, which the calibration of the simulation's free "
               "parameters (μ_rol, or the level) absorbs by construction; the looser packing it gives is the same "
               "at every rate too, and each fill's own bed-height level absorbs it: only an absolute packing "
               "(the bed's mass and height) or the angle of repose would show it";
      },
      .look_alikes = {},
      .apply = [](const VisitColumns&, const Baseline&, std::size_t, std::span<const double>, Prediction&) {},
      .describe = [](std::size_t, std::span<const double>, std::span<const double>) { return std::string(); },
  });
}

CandidatePtr grain_softening() {
  return make_candidate({
      .id = "grain_softening",
      .entry = "A5",
      .signature = "τ/σ falling across a moisture threshold where the grains' glass transition passes the test "
                   "temperature",
      .separating = "two test temperatures at fixed moisture, or DSC of the glass transition",
      .plan = "temperature",
      .variants =
          [](const VisitColumns& v) {
            const auto x = distinct(v.moisture_pct);
            const double lo = x.empty() ? 0 : x.front(), hi = x.empty() ? 1 : x.back();
            return std::vector<Variant>{
                {"threshold in moisture",
                 {{"friction_drop", "", -0.4, 0.4, false}, {"moisture_threshold_pct", "%", lo, hi, false}}}};
          },
      .cannot_constrain = [](const VisitColumns& v) -> std::optional<std::string> {
        if (!moisture_varies(v))
          return "one moisture level: a softened grain lowers τ/σ at every rate, which the calibration absorbs; a "
                 "moisture series is needed";
        return std::nullopt;
      },
      .look_alikes = {},
      .apply =
          [](const VisitColumns& v, const Baseline&, std::size_t, std::span<const double> th, Prediction& p) {
            // A Fermi-type drop across T_g(X) (Peleg 1993 form, catalogue A5), in moisture at the test
            // temperature; the width is fixed at 0.5 % moisture because two or three levels cannot set it.
            for (std::size_t i = 0; i < v.size(); ++i) {
              const double x = v.moisture_pct[i];
              if (!std::isfinite(x)) continue;
              p.delta[i] -= th[0] / (1.0 + std::exp(-(x - th[1]) / 0.5));
            }
          },
      .describe =
          [](std::size_t, std::span<const double> th, std::span<const double> hw) {
            return fmt::format("τ/σ lower by {} above {} moisture", with_error(th[0], hw[0], ""),
                               with_error(th[1], hw[1], "%"));
          },
  });
}

}  // namespace

void add_particle_candidates(std::vector<CandidatePtr>& to) {
  to.push_back(capillary_cohesion());
  to.push_back(bridge_lubrication());
  to.push_back(rate_dependent_friction());
  to.push_back(rolling_resistance());
  to.push_back(grain_softening());
}

}  // namespace rheo::diagnose
