// A3 rate-dependent contact friction: the grains' sliding friction weakens with slip speed
// (a Stribeck-type film build-up), and sticks and slips below the transition.
#include <algorithm>
#include <cmath>

#include "plant/effect.hpp"

namespace rheo::plant {
namespace {

class RateDependentFriction final : public Effect {
 public:
  explicit RateDependentFriction(const EffectValues& v) : v_(v) {}

  double slip_speed_m_s(const BedConditions& c, double gamma_dot) const {
    return v_.at("slip_speed_factor") * gamma_dot * c.particle_d_mm * 1e-3;  // v_t ≈ c_v γ̇ d (catalogue A3)
  }

  double bed_ratio(const BedConditions& c, double gamma_dot_true, double ratio) const override {
    // μ(v) = μ∞ + (μ0 − μ∞)/(1 + (v/v_c)^m) (catalogue A3, the rational Stribeck form); the bed's
    // τ/σ moves by dμ_bulk/dμ_contact times the contacts' change, relative to the static μ0.
    const double x = std::pow(slip_speed_m_s(c, gamma_dot_true) / v_.at("transition_speed_m_s"), v_.at("exponent"));
    const double lost = v_.at("friction_drop") * x / (1 + x);
    return ratio - v_.at("bulk_per_contact") * lost;
  }

  double Ft_noise_sd_N(const BedConditions& c) const override {
    if (c.plate_lifted || c.cell_rpm <= 0) return 0;
    // Stick–slip below the transition (moist food powders oscillate in Jenike cells, Opaliński et al. 2012).
    const double v = slip_speed_m_s(c, c.gamma_dot_per_s);
    return v < v_.at("transition_speed_m_s") ? std::min(0.02, 0.15 * v_.at("friction_drop")) : 0.0;
  }

 private:
  EffectValues v_;
};

}  // namespace

EffectType rate_dependent_friction_effect() {
  return {"rate_dependent_friction",
          "A3",
          "contact friction μ∞ + (μ0 − μ∞)/(1 + (v/v_c)^m) in the slip speed v = c_v γ̇ d; stick-slip noise below v_c",
          {{"friction_drop", "", 0.01, 0.3, 0.1, "μ0 − μ∞ of the contacts"},
           {"transition_speed_m_s", "m/s", 1e-3, 0.1, 0.01, "v_c, where half the drop is reached"},
           {"exponent", "", 1, 5, 3, "m, the sharpness of the transition"},
           {"slip_speed_factor", "", 0.1, 1, 0.3, "c_v in v = c_v γ̇ d"},
           {"bulk_per_contact", "", 0.2, 1, 0.5, "dμ_bulk/dμ_contact of a dense granular flow"}},
          [](const EffectValues& v) { return std::make_unique<RateDependentFriction>(v); }};
}

}  // namespace rheo::plant
