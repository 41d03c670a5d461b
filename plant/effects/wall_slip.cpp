// C13 wall slip: sandpaper finer than the grains, or clogged by moist fines, holds the bed with
// less friction than the bed holds itself, so the bed slides at the wall once τ reaches μ_w σ.
#include <algorithm>
#include <cmath>

#include "plant/effect.hpp"

namespace rheo::plant {
namespace {

class WallSlip final : public Effect {
 public:
  explicit WallSlip(const EffectValues& v) : v_(v) {}

  double wall_friction(const BedConditions& c) const {
    // Clogging, μ_w(t) = μ_w∞ + (μ_w0 − μ_w∞) e^{−t/t_cl} (catalogue C13), from each fill.
    return v_.at("wall_friction") * (1 + v_.at("clog_rise") * std::exp(-c.time_since_fill_s / v_.at("clog_time_s")));
  }

  double bed_ratio(const BedConditions& c, double, double ratio) const override {
    // τ capped at μ_w σ; a soft minimum over 0.01 so that the bed's slide starts without a kink.
    const double cap = wall_friction(c), w = 0.01;
    return 0.5 * (ratio + cap - std::sqrt((ratio - cap) * (ratio - cap) + w * w));
  }

  double Ft_noise_sd_N(const BedConditions& c) const override {
    return !c.plate_lifted && c.cell_rpm > 0 ? v_.at("slip_noise_N") : 0.0;  // a sliding bed is noisier
  }

 private:
  EffectValues v_;
};

}  // namespace

EffectType wall_slip_effect() {
  return {"wall_slip",
          "C13",
          "τ/σ capped at the sandpaper's friction μ_w, which clogs down with time after each fill; slip noise",
          {{"wall_friction", "", 0.05, 1.2, 0.3, "μ_w∞, the clogged sandpaper's friction (a cap on τ/σ)"},
           {"clog_rise", "", 0, 0.3, 0.05, "μ_w starts this fraction higher on a fresh fill"},
           {"clog_time_s", "s", 60, 10000, 1500, "t_cl of the clogging"},
           {"slip_noise_N", "N", 0, 0.05, 0.012, "extra SD of F_t while the bed slides"}},
          [](const EffectValues& v) { return std::make_unique<WallSlip>(v); }};
}

}  // namespace rheo::plant
