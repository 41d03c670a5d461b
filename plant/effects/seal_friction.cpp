// C12 seal friction: the seal and bearing drag with a part that the powder's lateral pressure
// makes (only while the plate loads the bed, so a lifted-plate tare never sees it) and a Stribeck
// part that fades with speed.
#include <cmath>

#include "plant/effect.hpp"

namespace rheo::plant {
namespace {

class SealFrictionEffect final : public Effect {
 public:
  explicit SealFrictionEffect(const EffectValues& v) : v_(v) {}
  double seal_Ft_N(const BedConditions& c) const override {
    if (c.cell_rpm <= 0) return 0;
    // T_seal = r_s[F0 + μ_s K σ A_s][1 + (k_S − 1) e^{−(v/v_S)²}] (catalogue C12), as force at the arm.
    const double x = c.cell_rpm / v_.at("stribeck_rpm");
    const double stribeck = std::exp(-x * x);
    double f = v_.at("stribeck_N") * stribeck;
    if (!c.plate_lifted)
      f += v_.at("load_N_per_kPa") * c.sigma_Pa / 1000 * (1 + (v_.at("stribeck_ratio") - 1) * stribeck);
    return f;
  }

 private:
  EffectValues v_;
};

}  // namespace

EffectType seal_friction_effect() {
  return {"seal_friction",
          "C12",
          "seal drag with a powder-pressure part (missed by a lifted-plate tare) and a Stribeck part fading with speed",
          {{"load_N_per_kPa", "N/kPa", 0.002, 0.05, 0.02, "seal force per kPa of σ on the bed (μ_s K A_s r_s/L)"},
           {"stribeck_ratio", "", 1, 5, 3, "k_S, static over sliding seal friction"},
           {"stribeck_rpm", "rpm", 5, 150, 40, "v_S as cell speed"},
           {"stribeck_N", "N", 0, 0.5, 0.1, "static seal excess with no load (in the tare where it is taken)"}},
          [](const EffectValues& v) { return std::make_unique<SealFrictionEffect>(v); }};
}

}  // namespace rheo::plant
