#pragma once
// The inverter-fed geared motor of the simulated drive: the drive's ramp generator (C0012/C0013),
// slip compensation (C0021), and an induction motor whose slip grows with load torque
// (physics-catalogue C11), with the current that torque draws. No clock: step() advances it.
#include <memory>

#include "profile/rig_profile.hpp"

namespace rheo::daq::lenze {

// Torque the cell asks of the gearbox output shaft: ConstantLoad below (`rheo serve lenze --load-Nm`),
// or the simulated rig's plant (rig/simulated_rig.cpp: the powder bed and the seal, plant/).
class LoadTorque {
 public:
  virtual ~LoadTorque() = default;
  virtual double cell_torque_Nm(double cell_speed_rpm) const = 0;
};

class ConstantLoad final : public LoadTorque {
 public:
  explicit ConstantLoad(double torque_Nm) : torque_Nm_(torque_Nm) {}
  // Friction-like: it opposes motion and vanishes at standstill.
  double cell_torque_Nm(double cell_speed_rpm) const override { return cell_speed_rpm > 0 ? torque_Nm_ : 0; }

 private:
  double torque_Nm_;
};

struct MotorParameters {
  int pole_pairs = 2;
  double rated_slip_rpm = 90;  // nameplate: n_sync - n_rated at 50 Hz
  double rated_torque_Nm = 1.7;
  double rated_current_A = 1.5;
  double no_load_current_A = 0.9;  // magnetising current
  double gear_ratio = 5;           // motor rpm / cell rpm
  double gear_efficiency = 0.9;    // eta_G in physics-catalogue C11
  // True rated slip over the nameplate value: a warm rotor slips more than the nameplate says,
  // so the drive's compensation, computed from the nameplate, is not exact.
  double slip_factor = 1.0;
  double coast_time_constant_s = 0.5;  // speed decay with pulses off

  static MotorParameters from_profile(const profile::Drive& drive);
};

struct DriveSettings {               // the codes the ramp generator and the compensation read
  double max_frequency_hz = 50;      // C0011
  double accel_time_s = 1;           // C0012: 0 -> C0011
  double decel_time_s = 1;           // C0013: C0011 -> 0
  double slip_compensation_pct = 0;  // C0021
};

class MotorModel {
 public:
  explicit MotorModel(MotorParameters motor) : motor_(motor) {}

  void set_load(std::shared_ptr<const LoadTorque> load) { load_ = std::move(load); }
  // Advances by dt. `running` = pulses enabled; when false the ramp is reset and the motor coasts.
  void step(double dt_s, double setpoint_hz, bool running, const DriveSettings& settings);

  double ramp_frequency_hz() const { return ramp_hz_; }
  double output_frequency_hz() const { return output_hz_; }  // C0050: ramp + compensation
  double motor_speed_rpm() const { return motor_rpm_; }
  double cell_speed_rpm() const { return motor_rpm_ / motor_.gear_ratio; }
  double motor_torque_Nm() const { return torque_Nm_; }
  double current_A() const { return current_A_; }  // C0054
  bool ramping() const { return ramping_; }
  const MotorParameters& parameters() const { return motor_; }

  // Slip at a motor-shaft torque under V/f: linear in torque (physics-catalogue C11).
  double slip_rpm_at(double motor_torque_Nm) const;
  // Stator current at a motor-shaft torque: magnetising and torque-producing parts in quadrature.
  double current_at(double motor_torque_Nm) const;

 private:
  MotorParameters motor_;
  std::shared_ptr<const LoadTorque> load_;
  double ramp_hz_ = 0;
  double output_hz_ = 0;
  double motor_rpm_ = 0;
  double torque_Nm_ = 0;
  double current_A_ = 0;
  bool ramping_ = false;
};

}  // namespace rheo::daq::lenze
