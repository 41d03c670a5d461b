// C15 load-cell drift: both load cells' zeros wander, a trend plus a random walk, each cell its own
// walk; the normal cell drifts by a share of the tangential cell's trend.
#include <cmath>

#include "plant/effect.hpp"

namespace rheo::plant {
namespace {

class LoadCellDrift final : public Effect {
 public:
  explicit LoadCellDrift(const EffectValues& v) : v_(v) {}
  void step(double dt_s, const BedConditions&, const std::function<double(int)>& normal) override {
    // F_meas = F + Z0 + z1 t (catalogue C15) with the zero also a random walk: σ_walk √t.
    const double hours = dt_s / 3600, walk = v_.at("walk_N_per_sqrt_h") * std::sqrt(hours);
    offsets_.Ft_N += v_.at("trend_N_per_h") * hours + walk * normal(0);
    offsets_.Fn_N += v_.at("normal_share") * v_.at("trend_N_per_h") * hours + walk * normal(1);
  }
  ForceOffsets force_offsets() const override { return offsets_; }

 private:
  EffectValues v_;
  ForceOffsets offsets_;
};

}  // namespace

EffectType load_cell_drift_effect() {
  return {"load_cell_drift",
          "C15",
          "zero drift of both load cells: a trend in time plus a random walk",
          {{"trend_N_per_h", "N/h", -0.5, 0.5, 0.15, "z1 of the tangential cell"},
           {"walk_N_per_sqrt_h", "N/√h", 0, 0.3, 0.03, "SD of the random walk after one hour"},
           {"normal_share", "", -1, 1, 0.5, "the normal cell's trend over the tangential cell's"}},
          [](const EffectValues& v) { return std::make_unique<LoadCellDrift>(v); }};
}

}  // namespace rheo::plant
