#include "sim/shear_cell.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

#include "sim/block_average.hpp"
#include "sim/contact_registry.hpp"
#include "sim/measurement.hpp"
#include "sim/momentum_balance.hpp"
#include "sim/steady_state.hpp"

namespace rheo::sim {
namespace {

// Diameters from a normal distribution truncated to [min, max] by rejection (Table 2).
class DiameterSampler {
 public:
  DiameterSampler(const Cell& c, std::mt19937_64& rng)
      : c_(c), rng_(rng), normal_(c.diameter_mean_mm, std::max(c.diameter_sd_mm, 1e-12)) {}
  double next_m() {
    if (c_.diameter_sd_mm <= 0) return c_.diameter_mean_mm * 1e-3;
    for (;;) {
      const double d = normal_(rng_);
      if (d >= c_.diameter_min_mm && d <= c_.diameter_max_mm) return d * 1e-3;
    }
  }

 private:
  const Cell& c_;
  std::mt19937_64& rng_;
  std::normal_distribution<double> normal_;
};

double mean_line(const Particles& p, Role role) {
  double sum = 0, n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.role[i] == role) {
      sum += p.y_m[i];
      n += 1;
    }
  return n > 0 ? sum / n : 0;
}

}  // namespace

ShearCell::ShearCell(const SimulationConfig& config, const std::string& source) : config_(config) {
  validate(config_, source);
  build();
}

void ShearCell::build() {
  const Cell& c = config_.cell;
  const Material& m = config_.material;
  const Numerics& n = config_.numerics;
  length_m_ = c.strip_length_mm * 1e-3;
  thickness_m_ = c.thickness_mm * 1e-3;
  const double d_mean = c.diameter_mean_mm * 1e-3, d_max = c.diameter_max_mm * 1e-3;
  std::mt19937_64 rng(n.seed);
  DiameterSampler diameters(c, rng);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);

  Particles p;
  // Rough walls: one layer of grains from the same distribution, one per slot of about a mean
  // diameter, jittered by +-0.1 d in y, glued to their wall.
  const int wall_count = std::max(3, static_cast<int>(std::floor(length_m_ / d_mean)));
  const double slot = length_m_ / wall_count;
  double wall_diameter_sum = 0;
  std::vector<double> wall_d(static_cast<std::size_t>(wall_count)), wall_jitter(wall_d.size());
  for (std::size_t k = 0; k < wall_d.size(); ++k) {
    wall_d[k] = std::min(diameters.next_m(), slot);
    wall_jitter[k] = 0.1 * d_mean * unit(rng);
    wall_diameter_sum += wall_d[k];
  }
  wall_diameter_m_ = wall_diameter_sum / wall_count;
  for (std::size_t k = 0; k < wall_d.size(); ++k)
    p.add((static_cast<double>(k) + 0.5) * slot, wall_jitter[k], wall_d[k] / 2, m.density_kg_m3, thickness_m_,
          Role::bottom_wall);

  // Flowing grains on a loose square grid above the bottom wall, with a little random motion.
  const double spacing = 1.02 * d_max;
  const int columns = std::max(1, static_cast<int>(std::floor(length_m_ / spacing)));
  const double column_width = length_m_ / columns;
  const double first_row = 1.2 * d_max;
  double top = 0, flow_mass = 0;
  for (int k = 0; k < c.particles; ++k) {
    const int row = k / columns, column = k % columns;
    const double d = diameters.next_m();
    const double x = (column + 0.5) * column_width + 0.01 * spacing * unit(rng);
    const double y = first_row + row * spacing;
    const std::size_t i = p.add(x, y, d / 2, m.density_kg_m3, thickness_m_, Role::flow);
    p.vx_m_s[i] = 0.01 * unit(rng);
    p.vy_m_s[i] = 0.01 * unit(rng);
    top = std::max(top, y);
    flow_mass += p.mass_kg[i];
  }
  flow_count_ = static_cast<std::size_t>(c.particles);

  // The lid: the same kind of layer, above the grid; one rigid body of lid_mass_factor times the
  // bed's mass, shared equally by its grains (as LAMMPS fix aveforce needs for a rigid motion).
  const double lid_mass = c.lid_mass_factor * flow_mass;
  for (std::size_t k = 0; k < wall_d.size(); ++k) {
    const double d = std::min(diameters.next_m(), slot);
    const std::size_t i = p.add((static_cast<double>(k) + 0.5) * slot, top + 1.2 * d_max + 0.1 * d_mean * unit(rng),
                                d / 2, m.density_kg_m3, thickness_m_, Role::lid);
    p.set_mass(i, lid_mass / wall_count);
  }

  Material scaled = m;
  scaled.shear_modulus_Pa *= n.stiffness_scale;
  ContactLaw law = build_contact_law(scaled);
  kappa_ = stiffness_number(m, n, c.normal_stress_Pa);

  double m_min = 1e300, r_min = 1e300, r_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    m_min = std::min(m_min, p.mass_kg[i]);
    r_min = std::min(r_min, p.radius_m[i]);
    r_max = std::max(r_max, p.radius_m[i]);
  }
  ContactScale scale;
  scale.mass_eff_min_kg = m_min / 2;
  scale.radius_eff_max_m = r_max / 2;
  scale.rolling_inertia_min_kgm2 = 0.75 * m_min * r_min * r_min;
  scale.force_max_N = n.force_scale * c.normal_stress_Pa * d_mean * thickness_m_;
  critical_step_s_ = law.critical_time_step_s(scale, &limiting_part_);

  DemOptions options;
  options.time_step_s = n.time_step_fraction * critical_step_s_;
  options.skin_m = n.skin_fraction * d_mean;
  options.max_overlap_fraction = n.max_overlap_fraction;
  options.threads = n.threads;
  options.simd = n.simd;
  dem_ = std::make_unique<DemSystem>(std::move(p), Box{length_m_, true}, std::move(law), options);
  auto gravity = std::make_unique<Gravity>(c.gravity_m_s2);
  gravity_ = gravity.get();
  dem_->add_particle_part(std::move(gravity));
  if (m.local_damping > 0) dem_->add_particle_part(std::make_unique<LocalDamping>(m.local_damping));
  auto lid = std::make_unique<LidServo>(grains_of_role(dem_->particles(), Role::lid), lid_mass);
  lid_ = lid.get();
  dem_->add_boundary(std::move(lid));
  auto bottom = std::make_unique<SlidingWall>(grains_of_role(dem_->particles(), Role::bottom_wall));
  bottom_wall_ = bottom.get();
  dem_->add_boundary(std::move(bottom));
}

double ShearCell::bottom_line_m() const { return mean_line(dem_->particles(), Role::bottom_wall); }
double ShearCell::lid_line_m() const { return mean_line(dem_->particles(), Role::lid); }

double ShearCell::gap_height_m() const { return lid_line_m() - bottom_line_m() - wall_diameter_m_; }

Vec2 ShearCell::lid_force_N() const { return force_sum_N(dem_->particles(), lid_->grains()); }
Vec2 ShearCell::bottom_force_N() const { return force_sum_N(dem_->particles(), bottom_wall_->grains()); }

double ShearCell::lid_stress_Pa() const { return lid_force_N().y / stress_area_m2(); }

void ShearCell::settle() {
  const Protocol& p = config_.protocol;
  gravity_->set_acceleration(config_.cell.gravity_m_s2 * p.settle_gravity_factor);
  const auto steps = static_cast<std::uint64_t>(std::ceil(p.settle_time_s / time_step_s()));
  for (std::uint64_t k = 0; k < steps; ++k) dem_->step();
  gravity_->set_acceleration(config_.cell.gravity_m_s2);
}

void ShearCell::compact() {
  Particles& p = dem_->particles();
  double bed_top = -1e300, lid_bottom = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.role[i] == Role::flow) bed_top = std::max(bed_top, p.y_m[i] + p.radius_m[i]);
    if (p.role[i] == Role::lid) lid_bottom = std::min(lid_bottom, p.y_m[i] - p.radius_m[i]);
  }
  const double drop = lid_bottom - bed_top;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.role[i] == Role::lid) p.y_m[i] -= drop;
  lid_->set_free(true);
  const double full_load = config_.cell.normal_stress_Pa * stress_area_m2();
  const auto steps = static_cast<std::uint64_t>(std::ceil(config_.protocol.compaction_time_s / time_step_s()));
  // The load rises linearly over the first half of the compaction: put on at once it would rest
  // on the few highest grains and drive their overlaps past the blow-up bound.
  const double ramp = std::max(1.0, 0.5 * static_cast<double>(steps));
  for (std::uint64_t k = 0; k < steps; ++k) {
    lid_->set_load_N(full_load * std::min(1.0, static_cast<double>(k + 1) / ramp));
    dem_->step();
  }
  lid_->set_load_N(full_load);
}

namespace {
double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace

ShearCell::Timing ShearCell::run_steps(double gamma_dot_per_s, std::uint64_t steps) {
  bottom_wall_->set_velocity_x(gamma_dot_per_s * gap_height_m());
  const double cpu_start = process_cpu_s();
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < steps; ++k) dem_->step();
  Timing t;
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t.cpu_s = process_cpu_s() - cpu_start;
  return t;
}

namespace {
// The sums of one record at one rate: what becomes a RatePoint if the record is kept.
struct RateRecord {
  RateRecord(double bottom_m, double d_mean_m, int layers, const Protocol& protocol, std::size_t bins_expected)
      : profile(bottom_m, d_mean_m, layers), detector(protocol.steady_count, protocol.steady_tolerance) {
    tau_bins.reserve(bins_expected);
    sigma_bins.reserve(bins_expected);
  }
  VelocityProfile profile;
  SteadyStateDetector detector;
  double tau = 0, sigma = 0, tau_b = 0, sigma_b = 0, gap_sum = 0, samples = 0;
  double phi = 0, coordination = 0, snapshots = 0;
  double bin_tau = 0, bin_sigma = 0;
  // The series for the standard errors: bin means of the lid's tau and sigma (one push per bin, not
  // per step) and the solid-fraction snapshots (only complete bins enter); the bed's x-momentum at
  // each snapshot, for the noise of its momentum balance.
  std::vector<double> tau_bins, sigma_bins, phi_series, momentum_kg_m_s;
  BlockAverage ratio_blocks;
  bool target_met = false;
};

// The flowing grains' total x-momentum.
double flow_momentum_x(const Particles& p) {
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.role[i] == Role::flow) sum += p.mass_kg[i] * p.vx_m_s[i];
  return sum;
}

}  // namespace

// The bed at a new rate must carry a new momentum, and only the walls can give it: left to them,
// the momentum spreads across the layer over a strain that grows as (h/d)^2 I (measured on the
// 4000-grain strip at 1200 1/s: lid and bottom shear stress still 55 % apart after 0.2 strain, 11 %
// after 12, 3 % after 24; docs/dem.md, "Spin-up"). Scaling every flowing grain's velocity and spin
// by the ratio of the wall speeds starts the bed at the new rate's momentum (the profile's shape
// changes little with the rate); the transient then only has to settle the shape and the dilation.
// Not before the first rate: a Couette profile imposed on the compacted bed at rest shears every
// layer at once before it can dilate (on a 160-grain strip at kappa 1000 that tripped the 5 %
// overlap bound), while the first rate's own spin-up from rest is short when it is the slowest.
void ShearCell::start_flow_profile(double wall_velocity_m_s) {
  const double previous = sheared_wall_velocity_m_s_;
  if (!(previous > 0)) return;
  Particles& p = dem_->particles();
  const double factor = wall_velocity_m_s / previous;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.role[i] != Role::flow) continue;
    p.vx_m_s[i] *= factor;
    p.vy_m_s[i] *= factor;
    p.spin_rad_s[i] *= factor;
  }
}

RatePoint ShearCell::shear(double gamma_dot_per_s, const ProgressSink& progress) {
  const Protocol& protocol = config_.protocol;
  const double dt = time_step_s();
  const double d_mean = config_.cell.diameter_mean_mm * 1e-3;
  const double gap = gap_height_m();
  const double wall_velocity = gamma_dot_per_s * gap;
  bottom_wall_->set_velocity_x(wall_velocity);
  if (protocol.spin_up == "rescale") start_flow_profile(wall_velocity);
  sheared_wall_velocity_m_s_ = wall_velocity;
  auto steps_for = [&](double strain) {
    return static_cast<std::uint64_t>(std::max(1.0, std::ceil(strain / (gamma_dot_per_s * dt))));
  };
  const std::uint64_t transient = steps_for(protocol.transient_strain);
  const std::uint64_t per_sample = steps_for(protocol.sample_strain);
  const std::uint64_t per_profile = steps_for(protocol.profile_interval_strain);
  const std::uint64_t max_steps = steps_for(protocol.max_strain);
  const std::uint64_t per_bin = steps_for(protocol.se_bin_strain);
  for (std::uint64_t k = 0; k < transient; ++k) dem_->step();

  const double bottom = bottom_line_m();
  const double area = stress_area_m2();
  const std::uint64_t record_budget = max_steps - transient;
  const std::uint64_t spin_up_limit = protocol.max_spin_up_strain > 0 ? steps_for(protocol.max_spin_up_strain) : 0;
  std::uint64_t steps = transient;
  std::uint64_t record_start = transient;
  std::optional<RateRecord> kept;
  MomentumBalance balance;
  for (;;) {
    RateRecord r(bottom, d_mean, std::max(1, static_cast<int>(std::floor((lid_line_m() - bottom) / d_mean))), protocol,
                 record_budget / per_bin + 1);
    std::uint64_t bin_left = per_bin;  // a countdown, not a division per step
    const std::uint64_t record_end = record_start + record_budget;
    while (steps < record_end) {
      dem_->step();
      ++steps;
      const Vec2 on_lid = lid_force_N(), on_bottom = bottom_force_N();
      const double tau_now = on_lid.x / area, sigma_now = on_lid.y / area;
      const double tau_b_now = -on_bottom.x / area;
      r.tau += tau_now;
      r.sigma += sigma_now;
      r.bin_tau += tau_now;
      r.bin_sigma += sigma_now;
      r.tau_b += tau_b_now;
      r.sigma_b += -on_bottom.y / area;
      r.samples += 1;
      const std::uint64_t recorded = steps - record_start;
      if (--bin_left == 0) {
        const double n = static_cast<double>(per_bin);
        r.tau_bins.push_back(r.bin_tau / n);
        r.sigma_bins.push_back(r.bin_sigma / n);
        r.bin_tau = r.bin_sigma = 0;
        bin_left = per_bin;
      }
      if (recorded % per_profile == 0) {
        const double lid = lid_line_m();
        r.profile.add_snapshot(dem_->particles());
        const double phi_now = solid_fraction(dem_->particles(), length_m_, bottom + 3 * d_mean, lid - 3 * d_mean);
        r.phi += phi_now;
        r.phi_series.push_back(phi_now);
        r.momentum_kg_m_s.push_back(flow_momentum_x(dem_->particles()));
        r.coordination += coordination_number(*dem_);
        r.gap_sum += lid - bottom - wall_diameter_m_;
        r.snapshots += 1;
      }
      if (recorded % per_sample == 0 && r.detector.add(r.tau / r.sigma)) {
        if (protocol.target_se <= 0) break;
        // With a target the paper's rule is necessary but not enough: go on until the blocked
        // relative SE is below it, at a level where the blocking criterion holds (a shorter series
        // gives a lower bound only, and stopping on it would stop on luck); guarded by the level
        // below, so that one low fluctuation of the top level does not end the run.
        r.ratio_blocks = block_average_ratio(r.tau_bins, r.sigma_bins);
        if (r.ratio_blocks.plateau &&
            r.ratio_blocks.se_guarded() < protocol.target_se * std::abs(r.ratio_blocks.mean)) {
          r.target_met = true;
          break;
        }
      }
    }
    if (r.samples > 0)
      balance = check_momentum_balance((r.tau_b - r.tau) / r.samples, r.momentum_kg_m_s, area,
                                       static_cast<double>(steps - record_start) * dt, r.tau / r.samples,
                                       protocol.balance_tolerance);
    kept.emplace(std::move(r));
    // The record is kept when the bed's momentum balance holds over it, or when the strain spent on
    // spinning up has reached its limit (the imbalance is then reported as it is).
    if (balance.balanced || steps - transient >= spin_up_limit) break;
    record_start = steps;
  }
  RateRecord& rec = *kept;
  const double tau = rec.tau, sigma = rec.sigma, samples = rec.samples, snapshots = rec.snapshots;
  const double tau_b = rec.tau_b, sigma_b = rec.sigma_b;
  const double phi = rec.phi, coordination = rec.coordination, gap_sum = rec.gap_sum;
  auto& profile = rec.profile;
  auto& detector = rec.detector;
  auto& tau_bins = rec.tau_bins;
  auto& sigma_bins = rec.sigma_bins;
  auto& phi_series = rec.phi_series;
  BlockAverage ratio_blocks = rec.ratio_blocks;
  const bool target_met = rec.target_met;
  RatePoint point;
  point.gamma_dot_per_s = gamma_dot_per_s;
  point.tau_Pa = tau / samples;
  point.sigma_Pa = sigma / samples;
  point.ratio = tau / sigma;
  point.bottom_tau_Pa = tau_b / samples;
  point.bottom_sigma_Pa = sigma_b / samples;
  point.wall_shear_imbalance = (point.bottom_tau_Pa - point.tau_Pa) / point.tau_Pa;
  point.wall_shear_imbalance_se = balance.se_Pa / std::abs(point.tau_Pa);
  point.momentum_balanced = balance.balanced;
  point.transient_steps = record_start;
  point.transient_strain = static_cast<double>(record_start) * gamma_dot_per_s * dt;
  point.solid_fraction = snapshots > 0 ? phi / snapshots : 0;
  point.coordination = snapshots > 0 ? coordination / snapshots : 0;
  point.gap_height_mm = snapshots > 0 ? gap_sum / snapshots * 1e3 : gap * 1e3;
  point.wall_velocity_m_s = wall_velocity;
  const auto heights = profile.heights_m();
  const auto velocities = profile.velocities_m_s();
  const ShearBand band = shear_band(heights, velocities, wall_velocity, d_mean);
  point.band_width_mm = band.width_m * 1e3;
  point.bulk_shear_rate_per_s = band.bulk_shear_rate_per_s;
  // GDR MiDi (2004): I = gamma_dot d / sqrt(P / rho_p).
  point.inertial_number =
      band.bulk_shear_rate_per_s * d_mean / std::sqrt(point.sigma_Pa / config_.material.density_kg_m3);
  for (std::size_t k = 0; k < heights.size(); ++k) {
    point.profile_height_mm.push_back(heights[k] * 1e3);
    point.profile_velocity_m_s.push_back(velocities[k]);
  }
  point.steps = steps;
  point.strain = static_cast<double>(steps) * gamma_dot_per_s * dt;
  point.steady = detector.steady();
  ratio_blocks = block_average_ratio(tau_bins, sigma_bins);
  const BlockAverage phi_blocks = block_average(phi_series);
  point.ratio_se = ratio_blocks.se;
  point.independent_blocks = ratio_blocks.blocks;
  point.se_plateau = ratio_blocks.plateau;
  point.ratio_block_strain = static_cast<double>(ratio_blocks.block_size * per_bin) * gamma_dot_per_s * dt;
  for (const auto& level : ratio_blocks.levels) {
    point.ratio_se_block_strain.push_back(static_cast<double>(level.block_size * per_bin) * gamma_dot_per_s * dt);
    point.ratio_se_by_block.push_back(level.se);
  }
  point.solid_fraction_se = phi_blocks.se;
  point.solid_fraction_blocks = phi_blocks.blocks;
  point.target_se = protocol.target_se;
  point.target_se_met = target_met;
  if (progress) {
    char line[300];
    std::snprintf(line, sizeof line,
                  "rate %g 1/s: tau/sigma = %.4f +- %.4f (SE, %zu blocks%s) after strain %.2f (%s%s, %llu steps; "
                  "walls %+.1f %% apart%s, %.2f strain dropped)",
                  gamma_dot_per_s, point.ratio, point.ratio_se, point.independent_blocks,
                  point.se_plateau ? "" : ", no plateau", point.strain, point.steady ? "steady" : "NOT steady",
                  protocol.target_se > 0 ? (target_met ? ", SE target met" : ", SE target NOT met") : "",
                  static_cast<unsigned long long>(steps), 100 * point.wall_shear_imbalance,
                  point.momentum_balanced ? "" : ", NOT balanced", point.transient_strain);
    progress(line);
  }
  return point;
}

}  // namespace rheo::sim
