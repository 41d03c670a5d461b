// C11 motor slip: the induction motor's rotor lags the field by a slip that grows with torque;
// the drive compensates the nameplate's slip, a warm rotor slips more than that.
#include "plant/effect.hpp"

namespace rheo::plant {
namespace {

class MotorSlip final : public Effect {
 public:
  explicit MotorSlip(const EffectValues& v) : factor_(v.at("slip_factor")) {}
  // n = (60/p)(f − s_N f_N T/T_N)/i (catalogue C11) with s_N this factor times the nameplate's:
  // the rotor resistance, and with it the slip, rises 0.4 %/K in aluminium [K].
  double motor_slip_factor() const override { return factor_; }

 private:
  double factor_;
};

}  // namespace

EffectType motor_slip_effect() {
  return {
      "motor_slip",
      "C11",
      "the motor's true slip over its nameplate's: the cell turns slower than set by a slip ∝ torque",
      {{"slip_factor", "", 1.05, 3, 2.5, "true rated slip / nameplate rated slip (the drive compensates the latter)"}},
      [](const EffectValues& v) { return std::make_unique<MotorSlip>(v); }};
}

}  // namespace rheo::plant
