// C17 moisture loss: the open gap and the shear's heat dry the bed during the run (Lewis's
// first-order drying, faster when warm), and τ/σ follows the bed's moisture.
#include <cmath>

#include "plant/effect.hpp"

namespace rheo::plant {
namespace {

class MoistureLoss final : public Effect {
 public:
  explicit MoistureLoss(const EffectValues& v) : v_(v) {}
  double moisture_rate_pct_per_s(const BedConditions& c) const override {
    // Lewis dX/dt = −k (X − X_e), k = k0 exp(−E_a/RT) with E_a = 40 kJ/mol, relative to the
    // ambient (catalogue C17).
    constexpr double activation_J_mol = 40e3, gas_constant = 8.314;
    const double arrhenius =
        std::exp(activation_J_mol / gas_constant * (1 / (c.ambient_C + 273.15) - 1 / (c.temperature_C + 273.15)));
    return -v_.at("drying_rate_per_s") * arrhenius * (c.moisture_pct - v_.at("equilibrium_pct"));
  }
  double bed_ratio(const BedConditions& c, double, double ratio) const override {
    return ratio + v_.at("ratio_per_pct") * (c.moisture_pct - c.moisture_at_fill_pct);
  }

 private:
  EffectValues v_;
};

}  // namespace

EffectType moisture_loss_effect() {
  return {"moisture_loss",
          "C17",
          "Lewis drying dX/dt = −k(X − X_e), Arrhenius in the bed's temperature; τ/σ follows the moisture",
          {{"drying_rate_per_s", "1/s", 1e-6, 1e-3, 2e-4, "k at the ambient temperature"},
           {"equilibrium_pct", "%", 4, 13, 9, "X_e with the lab's air"},
           {"ratio_per_pct", "1/%", 0.002, 0.03, 0.012, "dτ/σ per % of moisture (plant/bed_model.hpp's μ_s slope)"}},
          [](const EffectValues& v) { return std::make_unique<MoistureLoss>(v); }};
}

}  // namespace rheo::plant
