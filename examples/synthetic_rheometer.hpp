#pragma once
// A generator that turns the stated bed model (plant/bed_model.hpp) into a force log of a whole
// test plan (speeds up, tare with the plate lifted, repetitions), with first-order transients
// after every speed change and seeded Gaussian transducer noise. It makes the bundled example
// logs and the reduction's end-to-end tests.
#include <cstdint>
#include <vector>

#include "forcelog/force_log.hpp"
#include "plant/bed_model.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::examples {

using plant::PowderModel;
using plant::SealFriction;
using plant::steady_truth;
using plant::SteadyTruth;

struct TestPlan {
  std::vector<double> speeds_rpm = {5, 10, 20, 30, 50, 75, 100, 125, 150, 200, 250, 300};
  int repetitions = 3;
  double work_dwell_s = 45;
  double tare_dwell_s = 30;
  double ramp_s = 3;         // idle while the drive ramps between speeds
  double plate_move_s = 10;  // idle while the plate is lifted or lowered
  double sample_rate_hz = 5;
  double settle_time_constant_s = 4;  // first-order approach of the forces after a speed change
  double force_noise_N = 0.02;
  double height_noise_mm = 0.004;
  std::uint64_t seed = 2016;
};

// The whole plan as a rheo-forcelog/1 log: columns t_s, Fn_N, Ft_N, delta_mm, n_rpm, phase,
// setpoint_rpm, rep, drive_freq_hz.
forcelog::ForceLog generate_log(const profile::RigProfile& rig, const PowderModel& powder, const SealFriction& seal,
                                const TestPlan& plan, const std::string& material);

}  // namespace rheo::examples
