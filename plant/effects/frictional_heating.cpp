// C18 frictional heating: the shear's power warms the bed (the plant's thermal ODE,
// C dT/dt = P − h (T − T_amb), which always runs) and the bed's τ/σ falls as it warms.
#include "plant/effect.hpp"

namespace rheo::plant {
namespace {

class FrictionalHeating final : public Effect {
 public:
  explicit FrictionalHeating(const EffectValues& v) : per_K_(v.at("dratio_dT_per_K")) {}
  double bed_ratio(const BedConditions& c, double, double ratio) const override {
    return ratio - per_K_ * (c.temperature_C - c.ambient_C);  // linear in T near the ambient (catalogue C18)
  }

 private:
  double per_K_;
};

}  // namespace

EffectType frictional_heating_effect() {
  return {"frictional_heating",
          "C18",
          "τ/σ falling with the bed's temperature, which the shear power raises (plant thermal ODE)",
          {{"dratio_dT_per_K", "1/K", 5e-4, 2e-2, 4e-3, "loss of τ/σ per K above the ambient"}},
          [](const EffectValues& v) { return std::make_unique<FrictionalHeating>(v); }};
}

}  // namespace rheo::plant
