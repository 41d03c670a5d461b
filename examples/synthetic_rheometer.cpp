#include "examples/synthetic_rheometer.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "forcelog/write.hpp"
#include "reduction/equations.hpp"

namespace rheo::examples {
namespace {

// Standard normal deviates by Box-Muller on mt19937_64, whose output sequence the C++ standard
// fixes, so a seed gives the same log with any standard library.
class Noise {
 public:
  explicit Noise(std::uint64_t seed) : engine_(seed) {}
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;          // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

// Inverse of Eq. 3: the tangential force whose torque gives τ.
}  // namespace

forcelog::ForceLog generate_log(const profile::RigProfile& rig, const PowderModel& powder, const SealFriction& seal,
                                const TestPlan& plan, const std::string& material) {
  if (plan.sample_rate_hz <= 0 || plan.speeds_rpm.empty() || plan.repetitions < 1)
    throw std::invalid_argument("generate_log: a plan needs a positive rate, speeds and repetitions");
  forcelog::ForceLog log;
  log.source = "generated";
  log.rig = rig.id;
  log.sample_rate_hz = plan.sample_rate_hz;
  log.material = material;
  log.moisture_pct = powder.moisture_pct;
  log.metadata = {{"format", "rheo-forcelog/1"},
                  {"rig", rig.id},
                  {"sample_rate_hz", forcelog::number_text(plan.sample_rate_hz)},
                  {"material", material},
                  {"moisture_pct", forcelog::number_text(powder.moisture_pct)},
                  {"speed_source", "setpoint"},
                  {"operator", "examples/generate_forcelog"},
                  {"notes", "synthetic: mu(I) bed model, seal friction, first-order transients, seed " +
                                std::to_string(plan.seed)}};
  log.columns = {"t_s", "Fn_N", "Ft_N", "delta_mm", "n_rpm", "phase", "setpoint_rpm", "rep", "drive_freq_hz"};
  std::vector<std::string> drive_freq;

  Noise noise(plan.seed);
  const double dt = 1.0 / plan.sample_rate_hz;
  double t = 0, speed = 0, Fn = powder.Fn_at_rest_N, Ft = 0, delta = powder.bed_height_mm;
  std::size_t row = 0;
  // Appends rows for `duration_s`, with the speed ramping linearly toward `target_rpm` over the
  // first ramp_s and the forces relaxing toward the targets with the plan's time constant.
  auto emit = [&](forcelog::Phase phase, double duration_s, double target_rpm, double Fn_target, double Ft_target,
                  double delta_target, int rep) {
    const double start_speed = speed;
    const auto rows = static_cast<std::size_t>(std::llround(duration_s * plan.sample_rate_hz));
    const double relax = 1 - std::exp(-dt / plan.settle_time_constant_s);
    for (std::size_t i = 0; i < rows; ++i, ++row) {
      const double ramp_fraction = plan.ramp_s > 0 ? std::min(1.0, (static_cast<double>(i) * dt) / plan.ramp_s) : 1.0;
      speed = start_speed + (target_rpm - start_speed) * ramp_fraction;
      Fn += (Fn_target - Fn) * relax;
      Ft += (Ft_target - Ft) * relax;
      delta += (delta_target - delta) * relax;
      t = static_cast<double>(row) * dt;
      log.t_s.push_back(forcelog::recorded_value(t, 3));
      log.Fn_N.push_back(forcelog::recorded_value(Fn + plan.force_noise_N * noise.normal(), 4));
      log.Ft_N.push_back(forcelog::recorded_value(Ft + plan.force_noise_N * noise.normal(), 4));
      log.delta_mm.push_back(forcelog::recorded_value(delta + plan.height_noise_mm * noise.normal(), 4));
      log.n_rpm.push_back(forcelog::recorded_value(speed, 2));
      log.phase.push_back(phase);
      log.setpoint_rpm.push_back(target_rpm);
      log.rep.push_back(rep);
      // Inverter frequency for the motor speed, ignoring slip: f = p n_motor / 60 (lecom-protocol.md §5).
      drive_freq.push_back(forcelog::number_text(
          std::round(rig.drive.motor_pole_pairs * speed * rig.drive.gear_ratio / 60.0 * 100) / 100));
    }
  };

  using forcelog::Phase;
  for (int rep = 1; rep <= plan.repetitions; ++rep) {
    for (double rpm : plan.speeds_rpm) {
      const SteadyTruth s = steady_truth(rig, powder, seal, rpm);
      emit(Phase::idle, plan.ramp_s, rpm, s.Fn_N, s.Ft_N, s.bed_height_mm, rep);
      emit(Phase::work, plan.work_dwell_s, rpm, s.Fn_N, s.Ft_N, s.bed_height_mm, rep);
    }
    // Plate lifted: the load cells see the seal friction only.
    emit(Phase::idle, plan.plate_move_s, 0, seal.Fn_N, seal.Ft_N, powder.bed_height_mm, rep);
    for (double rpm : plan.speeds_rpm) {
      const SteadyTruth s = steady_truth(rig, powder, seal, rpm);
      emit(Phase::idle, plan.ramp_s, rpm, s.tare_Fn_N, s.tare_Ft_N, powder.bed_height_mm, rep);
      emit(Phase::tare, plan.tare_dwell_s, rpm, s.tare_Fn_N, s.tare_Ft_N, powder.bed_height_mm, rep);
    }
    emit(Phase::idle, plan.plate_move_s, 0, powder.Fn_at_rest_N, 0, powder.bed_height_mm, rep);
  }
  log.extra.emplace_back("drive_freq_hz", std::move(drive_freq));
  return log;
}

}  // namespace rheo::examples
