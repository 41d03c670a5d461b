// C16 centrifugal and vibration weakening: imbalance and gear mesh shake the cell with an
// intensity that grows as n², fluidising the bed a little and shaking the force signal.
#include <algorithm>

#include "plant/effect.hpp"

namespace rheo::plant {
namespace {

class CentrifugalVibration final : public Effect {
 public:
  explicit CentrifugalVibration(const EffectValues& v) : v_(v) {}
  double intensity(const BedConditions& c) const {
    // Γ_v = A_v (2π f_v)²/g with f_v ∝ n (catalogue C16): relative to its value at 300 rpm.
    const double x = c.cell_rpm / 300;
    return x * x;
  }
  double bed_ratio(const BedConditions& c, double, double ratio) const override {
    return ratio * (1 - v_.at("weakening_at_300rpm") * intensity(c));
  }
  double Ft_noise_sd_N(const BedConditions& c) const override {
    return c.cell_rpm > 0 ? v_.at("noise_at_300rpm_N") * intensity(c) : 0.0;
  }

 private:
  EffectValues v_;
};

}  // namespace

EffectType centrifugal_vibration_effect() {
  return {"centrifugal_vibration",
          "C16",
          "friction weakened ∝ n² by the cell's vibration, with extra F_t noise ∝ n²",
          {{"weakening_at_300rpm", "", 0.003, 0.15, 0.04, "relative loss of τ/σ at 300 rpm"},
           {"noise_at_300rpm_N", "N", 0, 0.05, 0.015, "extra SD of F_t at 300 rpm"}},
          [](const EffectValues& v) { return std::make_unique<CentrifugalVibration>(v); }};
}

}  // namespace rheo::plant
