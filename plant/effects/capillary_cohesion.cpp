// A1 capillary cohesion: pendular water bridges between the grains (Willett et al. 2000) summed
// into a bed cohesion (Rumpf), τ = c + μσ, with bridges that need time to form.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "plant/effect.hpp"

namespace rheo::plant {
namespace {

class CapillaryCohesion final : public Effect {
 public:
  explicit CapillaryCohesion(const EffectValues& v) : v_(v) {}

  // Static cohesion of the bed at a moisture (wet basis, %), Pa.
  double cohesion_Pa(const BedConditions& c) const {
    const double d = c.particle_d_mm * 1e-3, r = d / 2;
    const double dry_basis = c.moisture_pct / (100 - c.moisture_pct);
    const double free_water = std::max(0.0, dry_basis - v_.at("bound_water_pct") / 100);
    // Bridge volume from the free water: V_b = 2 V_p (ρ_s/ρ_w) (X − X_b)/Z_w (catalogue A1).
    const double grain_volume = std::numbers::pi * d * d * d / 6;
    const double volume = 2 * grain_volume * (c.particle_density_kg_m3 / 1000) * free_water / v_.at("wet_contacts");
    if (volume <= 0) return 0;
    // Willett et al. (2000) Langmuir 16:9396: F = 2π R Γ cos θ / (1 + 2.1 ŝ + 10 ŝ²), ŝ = (s/2)√(R/V).
    const double s_hat = (v_.at("asperity_gap_um") * 1e-6 / 2) * std::sqrt(r / volume);
    const double force = 2 * std::numbers::pi * r * v_.at("surface_tension_N_m") *
                         std::cos(v_.at("contact_angle_deg") * std::numbers::pi / 180) /
                         (1 + 2.1 * s_hat + 10 * s_hat * s_hat);
    // Rumpf (1958): c ≈ (1 − ε)/ε · F/d² (catalogue B8), on the share of contacts that are wet.
    const double porosity = v_.at("porosity");
    return v_.at("wet_contact_share") * (1 - porosity) / porosity * force / (d * d);
  }

  double bed_ratio(const BedConditions& c, double gamma_dot_true, double ratio) const override {
    // A contact lives t_c = k_t/γ̇; its bridge reaches 1 − exp(−t_c/τ_f) of its force (catalogue A1).
    const double contact_s = v_.at("contact_time_k") / std::max(gamma_dot_true, 1e-9);
    const double formed = 1 - std::exp(-contact_s / v_.at("formation_time_s"));
    return ratio + cohesion_Pa(c) * formed / std::max(c.sigma_Pa, 1.0);  // Mohr–Coulomb τ = c + μσ
  }

 private:
  EffectValues v_;
};

}  // namespace

EffectType capillary_cohesion_effect() {
  return {
      "capillary_cohesion",
      "A1",
      "liquid bridges at the free water (Willett force, Rumpf cohesion c, τ = c + μσ), formed over τ_f",
      {{"wet_contact_share", "", 0.005, 1, 0.3, "share of the bed's contacts that hold a bridge"},
       {"formation_time_s", "s", 1e-6, 0.1, 1e-5, "film-drainage time of a bridge; cohesion fades above γ̇ ≈ k_t/τ_f"},
       {"contact_time_k", "", 0.1, 1, 0.5, "k_t in the contact lifetime t_c = k_t/γ̇"},
       {"surface_tension_N_m", "N/m", 0.03, 0.075, 0.072, "Γ of the bridge liquid (water 0.072)"},
       {"contact_angle_deg", "deg", 0, 80, 40, "θ on starch or gluten"},
       {"bound_water_pct", "% dry basis", 5, 20, 11.8, "sorbed water that forms no bridge (semolina GAB monolayer)"},
       {"wet_contacts", "", 3, 8, 5, "Z_w, wet contacts per grain"},
       {"asperity_gap_um", "um", 0.5, 20, 5, "gap s held open by asperities"},
       {"porosity", "", 0.35, 0.6, 0.45, "ε of the sheared bed"}},
      [](const EffectValues& v) { return std::make_unique<CapillaryCohesion>(v); }};
}

}  // namespace rheo::plant
