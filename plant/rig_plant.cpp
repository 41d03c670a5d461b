#include "plant/rig_plant.hpp"

#include <cmath>
#include <numbers>

namespace rheo::plant {
namespace {

// SplitMix64 (Steele, Lea & Flood 2014): a counter-based generator, so that the noise of a
// sample depends on (seed, channel, index) alone.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double gaussian(std::uint64_t seed, std::uint64_t channel, std::uint64_t index) {
  const std::uint64_t a = splitmix64(seed ^ splitmix64(channel * 0x100000001b3ULL + index));
  const std::uint64_t b = splitmix64(a);
  const double u1 = (static_cast<double>(a >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(b >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);  // Box-Muller
}

// The fills' draws use their own channels, apart from the transducers' (0, 1, 2).
constexpr std::uint64_t fill_packing_channel = 16, fill_height_channel = 17;

}  // namespace

BedFill draw_fill(const PowderModel& nominal, const FillScatter& scatter, std::uint64_t seed, int number) {
  BedFill f;
  f.number = number;
  f.powder = nominal;
  const auto k = static_cast<std::uint64_t>(number);
  f.packing_deviation = scatter.packing_sd * gaussian(seed, fill_packing_channel, k);
  // μ_s = (mu_s_dry + mu_s_per_pct w)(1 + m ε): both terms scale, so μ_s's moisture slope does too.
  const double factor = 1 + scatter.friction_per_packing * f.packing_deviation;
  f.powder.mu_s_dry *= factor;
  f.powder.mu_s_per_pct *= factor;
  f.powder.curve_scale *= factor;
  f.powder.bed_height_mm += scatter.height_sd_mm * gaussian(seed, fill_height_channel, k);
  return f;
}

RigPlant::RigPlant(const profile::RigProfile& rig, PowderModel powder, SealFriction seal, TransducerNoise noise,
                   std::uint64_t seed, double settle_time_constant_s, FillScatter fill_scatter)
    : rig_(rig),
      powder_(powder),
      fill_scatter_(fill_scatter),
      seal_(seal),
      noise_(noise),
      seed_(seed),
      tau_s_(settle_time_constant_s) {
  fill_.powder = powder_;
  state_ = target(0);
}

const BedFill& RigPlant::new_fill() {
  fill_ = draw_fill(powder_, fill_scatter_, seed_, fill_.number + 1);
  return fill_;
}

PlantReadings RigPlant::target(double cell_speed_rpm) const {
  const double rpm = std::max(0.0, cell_speed_rpm);
  const PowderModel& bed = fill_.powder;
  const SteadyTruth s = steady_truth(rig_, bed, seal_, std::max(rpm, 1e-6));
  if (plate_lifted_) return {s.tare_Fn_N, seal_.Ft_N + seal_.Ft_per_rpm_N * rpm, bed.bed_height_mm};
  if (rpm <= 0) return {bed.Fn_at_rest_N, 0.0, bed.bed_height_mm};
  return {s.Fn_N, s.Ft_N, s.bed_height_mm};
}

void RigPlant::advance(double t_s, double cell_speed_rpm) {
  if (t_s <= t_s_) return;
  const PlantReadings goal = target(cell_speed_rpm);
  // First-order approach over the interval (exact for a constant goal).
  const double k = 1 - std::exp(-(t_s - t_s_) / tau_s_);
  state_.Fn_N += (goal.Fn_N - state_.Fn_N) * k;
  state_.Ft_N += (goal.Ft_N - state_.Ft_N) * k;
  state_.delta_mm += (goal.delta_mm - state_.delta_mm) * k;
  t_s_ = t_s;
}

PlantReadings RigPlant::read(std::uint64_t sample_index) const {
  const double drift = noise_.force_drift_N_per_h * t_s_ / 3600.0;
  return {state_.Fn_N + drift + noise_.force_sd_N * gaussian(seed_, 0, sample_index),
          state_.Ft_N + drift + noise_.force_sd_N * gaussian(seed_, 1, sample_index),
          state_.delta_mm + noise_.height_sd_mm * gaussian(seed_, 2, sample_index)};
}

double RigPlant::cell_torque_Nm() const { return plant::cell_torque_Nm(rig_.geometry, std::max(0.0, state_.Ft_N)); }

}  // namespace rheo::plant
