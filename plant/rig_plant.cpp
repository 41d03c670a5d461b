#include "plant/rig_plant.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "plant/effect_registry.hpp"
#include "reduction/equations.hpp"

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

// The fills' draws use their own channels, apart from the transducers' (0, 1, 2); the effects'
// extra F_t noise and their own draws theirs.
constexpr std::uint64_t fill_packing_channel = 16, fill_height_channel = 17, effect_noise_channel = 18,
                        effect_draw_channel = 32;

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
                   std::uint64_t seed, double settle_time_constant_s, FillScatter fill_scatter,
                   const std::vector<EffectSpec>& effects, BedThermal thermal)
    : rig_(rig),
      powder_(powder),
      fill_scatter_(fill_scatter),
      seal_(seal),
      noise_(noise),
      seed_(seed),
      tau_s_(settle_time_constant_s),
      thermal_(thermal),
      temperature_C_(thermal.ambient_C),
      moisture_pct_(powder.moisture_pct) {
  for (const auto& e : effects) effects_.push_back(make_effect(e));
  fill_.powder = powder_;
  const Goal g = target(0);
  state_ = g.readings;
  now_ = g.conditions;
}

RigPlant::~RigPlant() = default;
RigPlant::RigPlant(RigPlant&&) noexcept = default;

const BedFill& RigPlant::new_fill() {
  fill_ = draw_fill(powder_, fill_scatter_, seed_, fill_.number + 1);
  // Fresh powder from the jar: at the ambient temperature and the nominal moisture.
  temperature_C_ = thermal_.ambient_C;
  moisture_pct_ = fill_.powder.moisture_pct;
  fill_time_s_ = t_s_;
  return fill_;
}

double RigPlant::motor_slip_factor() const {
  double f = 1;
  for (const auto& e : effects_) f *= e->motor_slip_factor();
  return f;
}

BedConditions RigPlant::conditions(double rpm, const SteadyTruth& s) const {
  BedConditions c;
  c.cell_rpm = rpm;
  c.gamma_dot_per_s = rpm > 0 ? s.gamma_dot_per_s : 0;
  c.sigma_Pa = s.sigma_Pa;
  c.bed_height_mm = s.bed_height_mm;
  c.moisture_pct = moisture_pct_;
  c.moisture_at_fill_pct = fill_.powder.moisture_pct;
  c.temperature_C = temperature_C_;
  c.ambient_C = thermal_.ambient_C;
  c.time_s = t_s_;
  c.time_since_fill_s = t_s_ - fill_time_s_;
  c.particle_d_mm = fill_.powder.particle_d_mm;
  c.particle_density_kg_m3 = fill_.powder.particle_density_kg_m3;
  c.plate_lifted = plate_lifted_;
  return c;
}

RigPlant::Goal RigPlant::target(double cell_speed_rpm) const {
  const double rpm = std::max(0.0, cell_speed_rpm);
  const PowderModel& bed = fill_.powder;
  const SteadyTruth s = steady_truth(rig_, bed, seal_, std::max(rpm, 1e-6));
  Goal g;
  g.conditions = conditions(rpm, s);
  double seal_extra_N = 0;
  for (const auto& e : effects_) seal_extra_N += e->seal_Ft_N(g.conditions);
  if (plate_lifted_) {
    g.readings = {s.tare_Fn_N, seal_.Ft_N + seal_.Ft_per_rpm_N * rpm + seal_extra_N, bed.bed_height_mm};
    return g;
  }
  if (rpm <= 0) {
    g.readings = {bed.Fn_at_rest_N, 0.0, bed.bed_height_mm};
    return g;
  }
  // The effects see the bed at the rate the grains are sheared at.
  BedConditions c = g.conditions;
  for (const auto& e : effects_) c.gamma_dot_per_s = e->shear_rate_per_s(c);
  double ratio = bed_ratio(bed, c.gamma_dot_per_s, s.sigma_Pa);
  for (const auto& e : effects_) ratio = e->bed_ratio(g.conditions, c.gamma_dot_per_s, ratio);
  g.bed_tau_Pa = ratio * s.sigma_Pa;
  g.readings = {s.Fn_N, Ft_for_tau(rig_.geometry, g.bed_tau_Pa) + s.tare_Ft_N + seal_extra_N, s.bed_height_mm};
  return g;
}

void RigPlant::advance(double t_s, double cell_speed_rpm) {
  if (t_s <= t_s_) return;
  const double dt = t_s - t_s_;
  const Goal goal = target(cell_speed_rpm);
  const PlantReadings& aim = goal.readings;
  // First-order approach over the interval (exact for a constant goal).
  const double k = 1 - std::exp(-dt / tau_s_);
  state_.Fn_N += (aim.Fn_N - state_.Fn_N) * k;
  state_.Ft_N += (aim.Ft_N - state_.Ft_N) * k;
  state_.delta_mm += (aim.delta_mm - state_.delta_mm) * k;
  // The bed's heat balance (BedThermal), exact over the interval at constant power: P = τ A v at
  // the mean diameter, v = π D_m n / 60.
  const double power_W = goal.bed_tau_Pa * reduction::annulus_area_m2(rig_.geometry) * std::numbers::pi *
                         rig_.geometry.mean_diameter_mm * 1e-3 * std::max(0.0, cell_speed_rpm) / 60;
  const double equilibrium_C = thermal_.ambient_C + power_W / thermal_.heat_loss_W_K;
  temperature_C_ +=
      (equilibrium_C - temperature_C_) * (1 - std::exp(-thermal_.heat_loss_W_K * dt / thermal_.heat_capacity_J_K));
  for (const auto& e : effects_) moisture_pct_ += dt * e->moisture_rate_pct_per_s(goal.conditions);
  moisture_pct_ = std::max(0.0, moisture_pct_);
  ++steps_;
  for (std::size_t i = 0; i < effects_.size(); ++i) {
    const auto normal = [&](int draw) {
      return gaussian(seed_, effect_draw_channel + 4 * i + static_cast<std::uint64_t>(draw), steps_);
    };
    effects_[i]->step(dt, goal.conditions, normal);
  }
  t_s_ = t_s;
  now_ = goal.conditions;
}

PlantReadings RigPlant::read(std::uint64_t sample_index) const {
  const double drift = noise_.force_drift_N_per_h * t_s_ / 3600.0;
  ForceOffsets offsets;
  double extra_variance = 0;
  for (const auto& e : effects_) {
    const ForceOffsets o = e->force_offsets();
    offsets.Fn_N += o.Fn_N;
    offsets.Ft_N += o.Ft_N;
    const double sd = e->Ft_noise_sd_N(now_);
    extra_variance += sd * sd;
  }
  const double extra_Ft =
      extra_variance > 0 ? std::sqrt(extra_variance) * gaussian(seed_, effect_noise_channel, sample_index) : 0.0;
  return {state_.Fn_N + drift + offsets.Fn_N + noise_.force_sd_N * gaussian(seed_, 0, sample_index),
          state_.Ft_N + drift + offsets.Ft_N + extra_Ft + noise_.force_sd_N * gaussian(seed_, 1, sample_index),
          state_.delta_mm + noise_.height_sd_mm * gaussian(seed_, 2, sample_index)};
}

double RigPlant::cell_torque_Nm() const { return plant::cell_torque_Nm(rig_.geometry, std::max(0.0, state_.Ft_N)); }

}  // namespace rheo::plant
