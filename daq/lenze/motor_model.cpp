#include "daq/lenze/motor_model.hpp"

#include <algorithm>
#include <cmath>

namespace rheo::daq::lenze {

MotorParameters MotorParameters::from_profile(const profile::Drive& drive) {
  MotorParameters m;
  m.pole_pairs = drive.motor_pole_pairs;
  m.rated_slip_rpm = drive.rated_slip_rpm;
  m.rated_torque_Nm = drive.rated_torque_Nm;
  m.gear_ratio = drive.gear_ratio;
  return m;
}

double MotorModel::slip_rpm_at(double motor_torque_Nm) const {
  // s_N f_N T/T_N expressed in rpm: rated slip scales linearly with torque (C11, V/f region).
  return motor_.slip_factor * motor_.rated_slip_rpm * motor_torque_Nm / motor_.rated_torque_Nm;
}

double MotorModel::current_at(double motor_torque_Nm) const {
  // I^2 = I0^2 + I_q^2 with I_q proportional to torque, I_q = sqrt(I_N^2 - I0^2) at rated torque.
  double i0 = motor_.no_load_current_A;
  double iq_rated = std::sqrt(std::max(0.0, motor_.rated_current_A * motor_.rated_current_A - i0 * i0));
  double iq = iq_rated * motor_torque_Nm / motor_.rated_torque_Nm;
  return std::sqrt(i0 * i0 + iq * iq);
}

void MotorModel::step(double dt_s, double setpoint_hz, bool running, const DriveSettings& settings) {
  if (!running) {
    ramp_hz_ = 0;  // controller inhibit resets the ramp generator
    output_hz_ = 0;
    current_A_ = 0;
    torque_Nm_ = 0;
    ramping_ = false;
    motor_rpm_ *= std::exp(-dt_s / motor_.coast_time_constant_s);
    if (motor_rpm_ < 1e-3) motor_rpm_ = 0;
    return;
  }
  double target = std::clamp(setpoint_hz, -settings.max_frequency_hz, settings.max_frequency_hz);
  // Ramp times are from 0 to C0011 (lecom-protocol.md §3): the slope is C0011 / C0012 (or C0013).
  bool speeding_up = std::abs(target) > std::abs(ramp_hz_) && target * ramp_hz_ >= 0;
  double ramp_s = speeding_up ? settings.accel_time_s : settings.decel_time_s;
  double max_step = ramp_s > 0 ? settings.max_frequency_hz / ramp_s * dt_s : std::abs(target - ramp_hz_);
  double delta = std::clamp(target - ramp_hz_, -max_step, max_step);
  ramp_hz_ += delta;
  ramping_ = std::abs(target - ramp_hz_) > 1e-9;

  double direction = ramp_hz_ < 0 ? -1.0 : 1.0;
  double sync_rpm = 60.0 * std::abs(ramp_hz_) / motor_.pole_pairs;  // n_s = 60 f / p
  double cell_rpm_guess = std::max(std::abs(motor_rpm_), sync_rpm) / motor_.gear_ratio;
  // T_motor = T_cell / (i eta_G) (physics-catalogue C11).
  torque_Nm_ = load_ ? load_->cell_torque_Nm(cell_rpm_guess) / (motor_.gear_ratio * motor_.gear_efficiency) : 0.0;
  current_A_ = current_at(torque_Nm_);
  // The drive raises the output frequency by C0021 % of the rated slip frequency, scaled by the
  // torque it infers from the current (its own motor data equal the nameplate here).
  double compensation_hz = settings.slip_compensation_pct / 100.0 * motor_.pole_pairs * motor_.rated_slip_rpm / 60.0 *
                           torque_Nm_ / motor_.rated_torque_Nm;
  output_hz_ = ramp_hz_ + direction * (std::abs(ramp_hz_) > 0 ? compensation_hz : 0.0);
  double motor_sync_rpm = 60.0 * std::abs(output_hz_) / motor_.pole_pairs;
  motor_rpm_ = direction * std::max(0.0, motor_sync_rpm - slip_rpm_at(torque_Nm_));  // n = n_s - slip
}

}  // namespace rheo::daq::lenze
