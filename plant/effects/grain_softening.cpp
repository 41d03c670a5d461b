// A5 softening of wet grains: water plasticises gluten, whose glass transition Tg(X) falls through
// room temperature within 10-15 % moisture; as the bed warms past Tg its contacts lose friction.
#include <cmath>

#include "plant/effect.hpp"

namespace rheo::plant {
namespace {

class GrainSoftening final : public Effect {
 public:
  explicit GrainSoftening(const EffectValues& v) : v_(v) {}

  static double glass_transition_C(double moisture_pct) {
    // Gordon–Taylor Tg = (w_s Tg_s + k w_w Tg_w)/(w_s + k w_w); gluten Tg_s = 410 K, Tg_w = 136 K,
    // k = 4.3 gives Tg ≈ 30 °C at 13 % (Fujio & Lim 1989; catalogue A5).
    const double ww = moisture_pct / 100, ws = 1 - ww;
    return (ws * 410.0 + 4.3 * ww * 136.0) / (ws + 4.3 * ww) - 273.15;
  }

  double bed_ratio(const BedConditions& c, double, double ratio) const override {
    // Fermi transition (Peleg 1993): the share of the drop reached at T.
    const double share = 1 / (1 + std::exp((glass_transition_C(c.moisture_pct) - c.temperature_C) / v_.at("width_K")));
    return ratio - v_.at("bulk_per_contact") * v_.at("friction_drop") * share;
  }

 private:
  EffectValues v_;
};

}  // namespace

EffectType grain_softening_effect() {
  return {"grain_softening",
          "A5",
          "Gordon–Taylor Tg(X) of gluten; contact friction drops (Fermi) as the bed's temperature passes Tg",
          {{"friction_drop", "", 0.02, 0.3, 0.1, "glassy minus rubbery contact friction"},
           {"width_K", "K", 3, 15, 8, "a_T, width of the transition"},
           {"bulk_per_contact", "", 0.2, 1, 0.5, "dμ_bulk/dμ_contact of a dense granular flow"}},
          [](const EffectValues& v) { return std::make_unique<GrainSoftening>(v); }};
}

}  // namespace rheo::plant
