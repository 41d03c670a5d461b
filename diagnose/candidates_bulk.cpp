// Bulk-rheology candidates (physics catalogue §B): what the strip's flow may lack or add.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "diagnose/described_candidate.hpp"

namespace rheo::diagnose {
namespace {

CandidatePtr inertial_rheology() {
  return make_candidate({
      .id = "inertial_rheology",
      .entry = "B6, B7",
      .signature = "a monotonic rise of τ/σ with the inertial number I = γ̇ d √(ρ/σ) beyond the simulation's own",
      .separating = "a normal-stress series (the rise must collapse on γ̇/√σ)",
      .plan = "sigma_series",
      .variants =
          [](const VisitColumns&) {
            return std::vector<Variant>{{"μ(I)", {{"mu_rise", "", -0.3, 0.8, false}, {"I_0", "", 1e-4, 1.0, true}}}};
          },
      .cannot_constrain = {},
      .look_alikes =
          [](const VisitColumns& v) {
            return one_normal_stress(v) ? std::vector<std::string>{"bridge_lubrication"} : std::vector<std::string>{};
          },
      .apply =
          [](const VisitColumns& v, const Baseline& b, std::size_t, std::span<const double> th, Prediction& p) {
            // μ(I) = μ_s + (μ_2 − μ_s)/(1 + I_0/I) (Jop, Forterre & Pouliquen 2006), the part the DEM misses.
            for (std::size_t i = 0; i < v.size(); ++i) {
              const double I = b.inertial_number(i, v.gamma_dot_per_s[i]);
              p.delta[i] += th[0] * I / (I + th[1]);
            }
          },
      .describe =
          [](std::size_t, std::span<const double> th, std::span<const double> hw) {
            return fmt::format("μ(I) rising by {} with I_0 = {}", with_error(th[0], hw[0], ""),
                               with_error(th[1], hw[1], ""));
          },
  });
}

CandidatePtr cohesive_rheology() {
  return make_candidate({
      .id = "cohesive_rheology",
      .entry = "B8",
      .signature = "an excess of τ/σ ∝ 1/σ that fades with the inertial number (bonds broken faster than they form)",
      .separating = "a normal-stress series at several rates (the fading must follow γ̇/√σ, not γ̇ alone)",
      .plan = "sigma_series",
      .variants =
          [](const VisitColumns& v) {
            // I_c inside the recorded range of I, so that the fading is this candidate's own feature
            // (beyond it, it would be static cohesion, which capillary_cohesion states with one number less).
            const auto r = rate_range(v);
            const auto [s_lo, s_hi] = std::minmax_element(v.sigma_Pa.begin(), v.sigma_Pa.end());
            const double k = v.particle_d_mm * 1e-3 * std::sqrt(v.particle_density_kg_m3);
            const double I_lo = r.low_per_s * k / std::sqrt(*s_hi), I_hi = r.high_per_s * k / std::sqrt(*s_lo);
            return std::vector<Variant>{
                {"fading with I", {{"cohesion_Pa", "Pa", 1, 5000, true}, {"I_c", "", I_lo * 0.7, I_hi, true}}}};
          },
      .cannot_constrain = {},
      .look_alikes =
          [](const VisitColumns& v) {
            return one_normal_stress(v) ? std::vector<std::string>{"capillary_cohesion", "rate_dependent_friction"}
                                        : std::vector<std::string>{};
          },
      .apply =
          [](const VisitColumns& v, const Baseline& b, std::size_t, std::span<const double> th, Prediction& p) {
            // μ_eff = μ(I) + Δμ_c g(I), Δμ_c = c/σ (Mohr–Coulomb limit, catalogue B8), g = 1/(1 + (I/I_c)²).
            for (std::size_t i = 0; i < v.size(); ++i) {
              const double I = b.inertial_number(i, v.gamma_dot_per_s[i]);
              const double x = I / th[1];
              p.delta[i] += th[0] / v.sigma_Pa[i] / (1.0 + x * x);
            }
          },
      .describe =
          [](std::size_t, std::span<const double> th, std::span<const double> hw) {
            return fmt::format("cohesion {} fading above I_c = {}", with_error(th[0], hw[0], "Pa"),
                               with_error(th[1], hw[1], ""));
          },
  });
}

CandidatePtr shear_localisation() {
  return make_candidate({
      .id = "shear_localisation",
      .entry = "B9",
      .signature = "the curve shifted along the rate axis: the band of width w shears at V/w, not V/δ; data at two "
                   "bed heights collapse on n, not on γ̇",
      .separating = "two bed heights (a band makes the curves collapse on speed, not on the nominal rate)",
      .plan = "bed_heights",
      .variants =
          [](const VisitColumns& v) {
            const auto [lo, hi] = std::minmax_element(v.delta_mm.begin(), v.delta_mm.end());
            return std::vector<Variant>{{"band", {{"band_width_mm", "mm", *lo * 0.2, *hi * 1.2, true}}}};
          },
      .cannot_constrain = {},
      // Slip grows as torque over speed, a band rescales every rate alike: their shapes differ by
      // physics (the torque is recorded as F_t), so neither is the other's look-alike.
      .look_alikes = {},
      .apply =
          [](const VisitColumns& v, const Baseline&, std::size_t, std::span<const double> th, Prediction& p) {
            // γ̇_true = π D n / w_eff, w_eff = min(δ, w_b) (catalogue B9).
            for (std::size_t i = 0; i < v.size(); ++i) p.rate_factor[i] *= std::max(1.0, v.delta_mm[i] / th[0]);
          },
      .describe = [](std::size_t, std::span<const double> th,
                     std::span<const double> hw) { return "a shear band " + with_error(th[0], hw[0], "mm") + " wide"; },
  });
}

CandidatePtr dilatancy() {
  return make_candidate({
      .id = "dilatancy",
      .entry = "B10",
      .signature = "the bed height rising with the inertial number, with transients after each speed step",
      .separating = "the bed-height transients after speed steps, against the simulated solid fraction",
      .plan = "sigma_series",
      .variants =
          [](const VisitColumns&) {
            return std::vector<Variant>{{"φ falling with I", {{"dphi_dI", "", 0.01, 3.0, true}}}};
          },
      .cannot_constrain = [](const VisitColumns& v) -> std::optional<std::string> {
        // Eq. 4 takes the measured height, so τ/σ(γ̇) does not show dilatancy; only the bed height can.
        if (!v.curves_give_solid_fraction)
          return "dilatancy moves the bed height, and Eq. 4 already takes the measured height, so τ/σ(γ̇) does not "
                 "show it; the simulated curve gives no solid fraction to predict the bed height from";
        if (v.delta_se_mm.size() != v.size()) return "the logs carry no bed height";
        return std::nullopt;
      },
      .look_alikes = {},
      .apply =
          [](const VisitColumns& v, const Baseline& b, std::size_t, std::span<const double> th, Prediction& p) {
            // φ = φ_c − Δφ·I beyond the simulation's own, so a bed of fixed mass stands at δ ∝ 1/φ (catalogue B10).
            for (std::size_t i = 0; i < v.size(); ++i)
              p.phi_shift[i] += th[0] * b.inertial_number(i, v.gamma_dot_per_s[i]);
          },
      .describe =
          [](std::size_t, std::span<const double> th, std::span<const double> hw) {
            return fmt::format("the packing loosening with the inertial number beyond the simulation's, Δφ/ΔI = {}",
                               with_error(th[0], hw[0], ""));
          },
  });
}

}  // namespace

void add_bulk_candidates(std::vector<CandidatePtr>& to) {
  to.push_back(inertial_rheology());
  to.push_back(cohesive_rheology());
  to.push_back(shear_localisation());
  to.push_back(dilatancy());
}

}  // namespace rheo::diagnose
