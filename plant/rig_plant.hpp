#pragma once
// The rig as a physical system for a dry run: the powder bed under the plate (or the seal alone
// with the plate lifted) answering the cell's actual speed with first-order dynamics, seen
// through transducers with seeded noise and a slow drift.
#include <cstdint>
#include <vector>

#include "plant/bed_model.hpp"
#include "plant/effect.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::plant {

struct TransducerNoise {
  double force_sd_N = 0.02;
  double height_sd_mm = 0.004;
  double force_drift_N_per_h = 0.0;  // load-cell zero drift (physics catalogue C15)
};

struct PlantReadings {
  double Fn_N = 0, Ft_N = 0, delta_mm = 0;
};

// The bed's temperature, C dT/dt = P − h (T − T_amb) with P the shear power τ A (π D_m n/60)
// (physics catalogue C18): the bed and the trough ring it touches warm together, and lose heat to
// the cell and the air [E: estimates; a thermocouple in the bed would measure them]. Always
// integrated; only effects that depend on the temperature (frictional_heating, grain_softening,
// moisture_loss) make it matter. A fresh fill starts at the ambient.
struct BedThermal {
  double ambient_C = 22;
  double heat_capacity_J_K = 250;
  double heat_loss_W_K = 0.5;
};

// A real bed differs from fill to fill: the operator pours, levels and sets the plate by hand, so
// each fill packs a little differently and sits at a slightly different height. The stated model
// (assumptions, not measurements; set both SDs to 0 for the noise-free bed):
//   each fill k draws ε_k ~ N(0, packing_sd), the relative deviation of the bed's bulk solid
//     fraction from its mean (1.5 %: hand-poured, levelled beds of a fine powder; assumed);
//   its static friction follows the packing, μ_s,k = μ_s (1 + friction_per_packing ε_k) (a denser
//     bed has more contacts, and in a moist powder more liquid bridges; 1:1 assumed);
//   its height at rest is where the operator set it, δ_k = δ + N(0, height_sd_mm) (0.03 mm: a
//     third of the bundled plan's ±0.10 mm tolerance, so that a setting is almost always in it).
// Through μ(I) this gives τ/σ_n an SD between fills of 1.5 % at 5 rpm (0.009), falling to 0.6 %
// at 300 rpm (0.005), where μ_2 weighs more than μ_s; σ_n, set by the plate's weight, barely moves.
// The draws depend on (seed, k) alone: a seed reproduces its fills.
struct FillScatter {
  double packing_sd = 0.015;
  double friction_per_packing = 1.0;
  double height_sd_mm = 0.03;
};

struct BedFill {
  int number = 0;                // 1 = the first fill; 0 = the nominal bed (no fill drawn yet)
  double packing_deviation = 0;  // ε
  PowderModel powder;            // the nominal powder with this fill's μ_s and bed height
};

// Fill `number` (1, 2, ...) of `nominal` under `scatter`, seeded by `seed`.
BedFill draw_fill(const PowderModel& nominal, const FillScatter& scatter, std::uint64_t seed, int number);

// Not thread-safe: the simulated rig serialises access.
class RigPlant {
 public:
  RigPlant(const profile::RigProfile& rig, PowderModel powder, SealFriction seal, TransducerNoise noise,
           std::uint64_t seed, double settle_time_constant_s = 4.0, FillScatter fill_scatter = {},
           const std::vector<EffectSpec>& effects = {}, BedThermal thermal = {});
  ~RigPlant();
  RigPlant(RigPlant&&) noexcept;

  // The operator fills the cell afresh (the plan's "fill the cell" prompt): the next fill is drawn
  // (draw_fill) and the bed answers with it from now on. Returns it.
  const BedFill& new_fill();
  // The bed now: the nominal one until the first new_fill().
  const BedFill& fill() const { return fill_; }

  void lift_plate() { plate_lifted_ = true; }
  void lower_plate() { plate_lifted_ = false; }
  bool plate_lifted() const { return plate_lifted_; }

  // Integrates the bed from the last time to t_s at the given cell speed.
  void advance(double t_s, double cell_speed_rpm);
  // What the transducers read at sample `index` (noise is a function of the seed, the channel
  // and the index only, so a replay gives the same values whatever the call order).
  PlantReadings read(std::uint64_t sample_index) const;
  // Torque the bed and the seal put on the cell now (the drive's load).
  double cell_torque_Nm() const;
  // Noise-free state, for tests.
  PlantReadings state() const { return state_; }
  double time_s() const { return t_s_; }
  // The bed's temperature and moisture now (BedThermal; an effect's drying).
  double temperature_C() const { return temperature_C_; }
  double moisture_pct() const { return moisture_pct_; }
  // The concealed effects' product of motor slip factors (1 without motor_slip): the simulated
  // drive's true slip over its nameplate slip.
  double motor_slip_factor() const;

 private:
  struct Goal {
    PlantReadings readings;
    double bed_tau_Pa = 0;  // the bed's shear stress (0 with the plate lifted or at rest)
    BedConditions conditions;
  };
  Goal target(double cell_speed_rpm) const;
  BedConditions conditions(double cell_speed_rpm, const SteadyTruth& s) const;

  profile::RigProfile rig_;
  PowderModel powder_;  // nominal
  FillScatter fill_scatter_;
  BedFill fill_;  // the bed in the cell
  SealFriction seal_;
  TransducerNoise noise_;
  std::uint64_t seed_;
  double tau_s_;
  bool plate_lifted_ = true;
  double t_s_ = 0;
  PlantReadings state_;
  std::vector<EffectPtr> effects_;
  BedThermal thermal_;
  double temperature_C_ = 22, moisture_pct_ = 0, fill_time_s_ = 0;
  std::uint64_t steps_ = 0;
  BedConditions now_;  // the conditions of the last advance, for read()
};

}  // namespace rheo::plant
