// B9 shear localisation: shear gathers in a band narrower than the bed, so the grains see V/w_b
// rather than the V/δ of Eq. 2.
#include <algorithm>

#include "plant/effect.hpp"

namespace rheo::plant {
namespace {

class ShearLocalisation final : public Effect {
 public:
  explicit ShearLocalisation(const EffectValues& v) : width_mm_(v.at("band_width_mm")) {}
  double shear_rate_per_s(const BedConditions& c) const override {
    // γ̇_true = π D_m n / w_eff, w_eff = min(δ, w_b) (catalogue B9).
    return c.gamma_dot_per_s * c.bed_height_mm / std::min(c.bed_height_mm, width_mm_);
  }

 private:
  double width_mm_;
};

}  // namespace

EffectType shear_localisation_effect() {
  return {"shear_localisation",
          "B9",
          "a shear band of width w_b < δ: the grains see the rate γ̇ δ / w_b",
          {{"band_width_mm", "mm", 0.5, 6, 1.5, "w_b, 5-20 grain diameters; no effect where w_b ≥ δ"}},
          [](const EffectValues& v) { return std::make_unique<ShearLocalisation>(v); }};
}

}  // namespace rheo::plant
