#include "sim/dem_system.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <sstream>

namespace rheo::sim {
namespace {
constexpr std::size_t npos = static_cast<std::size_t>(-1);

// Minimum image in a periodic strip: positions are wrapped at each neighbour build and move far
// less than half a period between builds, so one correction suffices.
// Runs body(i) for i in [0, n): a plain loop on one thread (no OpenMP runtime call per phase),
// a static OpenMP schedule otherwise. Every index writes only its own outputs, so the result does
// not depend on the number of threads.
template <typename Body>
void parallel_for(std::ptrdiff_t n, int threads, Body&& body) {
  if (threads <= 1) {
    for (std::ptrdiff_t s = 0; s < n; ++s) body(static_cast<std::size_t>(s));
    return;
  }
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::ptrdiff_t s = 0; s < n; ++s) body(static_cast<std::size_t>(s));
}

// Keeps the smallest index reported from any thread (rare events: blow-ups).
void keep_smallest(std::atomic<std::size_t>& slot, std::size_t index) {
  std::size_t seen = slot.load(std::memory_order_relaxed);
  while (index < seen && !slot.compare_exchange_weak(seen, index, std::memory_order_relaxed)) {
  }
}

inline double periodic_dx(double dx, double length, double half) {
  if (dx > half) return dx - length;
  if (dx < -half) return dx + length;
  return dx;
}

std::string describe(std::uint64_t step, std::size_t particle, const Particles& p,
                     const std::string& what) {
  std::ostringstream out;
  out << "simulation blew up at step " << step << ", particle " << particle << " (x = "
      << p.x_m[particle] * 1e3 << " mm, y = " << p.y_m[particle] * 1e3 << " mm): " << what;
  return out.str();
}
}  // namespace

DemSystem::DemSystem(Particles particles, Box box, ContactLaw law, DemOptions options)
    : particles_(std::move(particles)), box_(box), law_(std::move(law)), options_(options) {
  if (!(options_.time_step_s > 0)) throw std::invalid_argument("DemSystem: time step must be > 0");
  const std::size_t n = particles_.size();
  inverse_mass_.resize(n);
  inverse_inertia_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (particles_.role[k] == Role::lid) lid_members_.push_back(k);
    if (particles_.role[k] == Role::bottom_wall) bottom_members_.push_back(k);
    inverse_mass_[k] = 1.0 / particles_.mass_kg[k];
    inverse_inertia_[k] = 1.0 / particles_.inertia_kgm2[k];
    if (particles_.role[k] != Role::flow) continue;
    if (!flow_runs_.empty() && flow_runs_.back().second == k) flow_runs_.back().second = k + 1;
    else flow_runs_.emplace_back(k, k + 1);
  }
}

ParticlePart* DemSystem::particle_part(const std::string& name) {
  for (auto& part : particle_parts_)
    if (part->name() == name) return part.get();
  return nullptr;
}

void DemSystem::step() {
  if (steps_ == 0 && need_build_) {
    find_neighbours();
    compute_contact_forces();
    apply_particle_parts();
  }
  integrate_first_half();
  move_walls();
  if (skin_used_up()) find_neighbours();
  compute_contact_forces();
  apply_particle_parts();
  integrate_second_half();
  ++steps_;
  time_s_ += options_.time_step_s;
  check_blow_up();
}

void DemSystem::integrate_first_half() {
  Particles& p = particles_;
  const double dt = options_.time_step_s;
  const double half_dt = 0.5 * dt;
  double* const vx = p.vx_m_s.data();
  double* const vy = p.vy_m_s.data();
  double* const w = p.spin_rad_s.data();
  double* const x = p.x_m.data();
  double* const y = p.y_m.data();
  const double* const fx = p.fx_N.data();
  const double* const fy = p.fy_N.data();
  const double* const torque = p.torque_Nm.data();
  const double* const inv_m = inverse_mass_.data();
  const double* const inv_i = inverse_inertia_.data();
  for (const auto& run : flow_runs_) {
    // Not a structured binding: clang before 16 (clang-tidy) cannot capture one in a lambda or an
    // OpenMP region.
    const std::size_t begin = run.first;
    const std::size_t end = run.second;
    parallel_for(static_cast<std::ptrdiff_t>(end - begin), options_.threads, [&](std::size_t k) {
      const std::size_t i = begin + k;
      // Velocity Verlet (Swope et al. 1982), as LAMMPS fix nve/sphere: half kick, then drift.
      vx[i] += half_dt * fx[i] * inv_m[i];
      vy[i] += half_dt * fy[i] * inv_m[i];
      w[i] += half_dt * torque[i] * inv_i[i];
      x[i] += dt * vx[i];
      y[i] += dt * vy[i];
    });
  }
  if (drive_.lid_free && !lid_members_.empty()) {
    const double force = wall_forces_.lid_y_N - drive_.lid_load_N;
    lid_velocity_m_s_ += 0.5 * dt * force / drive_.lid_mass_kg;
    for (const auto k : lid_members_) {
      p.y_m[k] += dt * lid_velocity_m_s_;
      p.vy_m_s[k] = lid_velocity_m_s_;
    }
  }
}

void DemSystem::move_walls() {
  Particles& p = particles_;
  const double dt = options_.time_step_s;
  for (const auto k : bottom_members_) {
    p.vx_m_s[k] = drive_.bottom_velocity_x_m_s;
    p.x_m[k] += dt * drive_.bottom_velocity_x_m_s;
  }
}

bool DemSystem::skin_used_up() const {
  if (need_build_) return true;
  const Particles& p = particles_;
  const double limit = 0.25 * options_.skin_m * options_.skin_m;  // (skin / 2)^2
  const auto n = static_cast<std::ptrdiff_t>(p.size());
  const double* const x = p.x_m.data();
  const double* const y = p.y_m.data();
  const double* const x0 = x_at_build_.data();
  const double* const y0 = y_at_build_.data();
  // The largest displacement since the build (a max is exact, so any split gives the same answer).
  double largest = 0;
  if (options_.threads <= 1) {
    for (std::ptrdiff_t i = 0; i < n; ++i)
      largest = std::max(largest, (x[i] - x0[i]) * (x[i] - x0[i]) + (y[i] - y0[i]) * (y[i] - y0[i]));
  } else {
#pragma omp parallel for schedule(static) num_threads(options_.threads) reduction(max : largest)
    for (std::ptrdiff_t i = 0; i < n; ++i)
      largest = std::max(largest, (x[i] - x0[i]) * (x[i] - x0[i]) + (y[i] - y0[i]) * (y[i] - y0[i]));
  }
  return largest > limit;
}

void DemSystem::wrap_periodic() {
  if (!box_.periodic_x) return;
  Particles& p = particles_;
  const double length = box_.length_x_m;
  for (std::size_t i = 0; i < p.size(); ++i) p.x_m[i] -= length * std::floor(p.x_m[i] / length);
}

void DemSystem::find_neighbours() {
  wrap_periodic();
  double r_max = 0;
  for (const double r : particles_.radius_m) r_max = std::max(r_max, r);
  const double reach = options_.skin_m + law_.range_m(r_max);
  std::vector<PairIndex> fresh;
  grid_.build(particles_, box_, reach, fresh);

  // Carry the histories of the pairs that stay (both lists are sorted by (i, j)).
  std::vector<ContactHistory> carried(fresh.size());
  std::vector<std::uint8_t> carried_touching(fresh.size(), 0);
  std::size_t old = 0;
  for (std::size_t k = 0; k < fresh.size(); ++k) {
    while (old < pairs_.size() && (pairs_[old].i < fresh[k].i ||
                                   (pairs_[old].i == fresh[k].i && pairs_[old].j < fresh[k].j)))
      ++old;
    if (old < pairs_.size() && pairs_[old].i == fresh[k].i && pairs_[old].j == fresh[k].j) {
      carried[k] = history_[old];
      carried_touching[k] = touching_[old];
    }
  }
  pairs_ = std::move(fresh);
  history_ = std::move(carried);
  touching_ = std::move(carried_touching);
  pair_constants_.resize(pairs_.size());
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const std::size_t i = pairs_[k].i, j = pairs_[k].j;
    const Particles& p = particles_;
    const double ri = p.radius_m[i], rj = p.radius_m[j], mi = p.mass_kg[i], mj = p.mass_kg[j];
    PairConstants& c = pair_constants_[k];
    c.touch_m = ri + rj;
    c.radius_eff_m = ri * rj / (ri + rj);
    c.mass_eff_kg = mi * mj / (mi + mj);
    c.mass_eff_sqrt = std::sqrt(c.mass_eff_kg);
    c.rolling_inertia_kgm2 =
        1.0 / (1.0 / (p.inertia_kgm2[i] + mi * ri * ri) + 1.0 / (p.inertia_kgm2[j] + mj * rj * rj));
  }
  pair_fx_.assign(pairs_.size(), 0);
  pair_fy_.assign(pairs_.size(), 0);
  pair_torque_i_.assign(pairs_.size(), 0);
  pair_torque_j_.assign(pairs_.size(), 0);

  const std::size_t n = particles_.size();
  member_start_.assign(n + 1, 0);
  for (const auto& pr : pairs_) {
    ++member_start_[pr.i + 1];
    ++member_start_[pr.j + 1];
  }
  for (std::size_t k = 0; k < n; ++k) member_start_[k + 1] += member_start_[k];
  member_entry_.assign(member_start_[n], 0);
  std::vector<std::uint32_t> fill(member_start_.begin(), member_start_.end() - 1);
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    member_entry_[fill[pairs_[k].i]++] = static_cast<std::uint32_t>(2 * k);
    member_entry_[fill[pairs_[k].j]++] = static_cast<std::uint32_t>(2 * k + 1);
  }
  x_at_build_ = particles_.x_m;
  y_at_build_ = particles_.y_m;
  need_build_ = false;
  ++builds_;
}

void DemSystem::compute_contact_forces() {
  Particles& p = particles_;
  const double dt = options_.time_step_s;
  const double length = box_.length_x_m;
  const bool periodic = box_.periodic_x;
  const double half = 0.5 * length;
  const bool ranged = law_.has_range();
  const double max_overlap = options_.max_overlap_fraction;
  const auto pair_count = static_cast<std::ptrdiff_t>(pairs_.size());
  std::atomic<std::size_t> first_bad{npos};

  // The force on i of pair k (j gets the opposite) and the torques on both; false for a pair
  // that does not touch (and has no range), which then carries nothing.
  auto pair_force = [&](std::size_t k, double& fx, double& fy, double& torque_i, double& torque_j)
                        __attribute__((always_inline)) {
    const std::size_t i = pairs_[k].i, j = pairs_[k].j;
    const double dx = periodic ? periodic_dx(p.x_m[i] - p.x_m[j], length, half) : p.x_m[i] - p.x_m[j];
    const double dy = p.y_m[i] - p.y_m[j];
    const double r2 = dx * dx + dy * dy;
    const PairConstants& pc = pair_constants_[k];
    const double ri = p.radius_m[i], rj = p.radius_m[j];
    const double touch = pc.touch_m;
    if (!ranged && r2 >= touch * touch) {
      // The history of a pair that was not touching is already zero.
      if (touching_[k] != 0) {
        touching_[k] = 0;
        history_[k] = ContactHistory{};
      }
      return false;
    }
    const double r = std::sqrt(r2);
    const double inverse_r = 1.0 / r;
    const double nx = dx * inverse_r, ny = dy * inverse_r;
    const double tx = -ny, ty = nx;
    ContactGeometry g;
    g.overlap_m = touch - r;
    if (g.overlap_m > max_overlap * std::min(ri, rj)) keep_smallest(first_bad, k);
    g.radius_eff_m = pc.radius_eff_m;
    g.mass_eff_kg = pc.mass_eff_kg;
    g.mass_eff_sqrt = pc.mass_eff_sqrt;
    g.rolling_inertia_kgm2 = pc.rolling_inertia_kgm2;
    const double vrx = p.vx_m_s[i] - p.vx_m_s[j], vry = p.vy_m_s[i] - p.vy_m_s[j];
    g.normal_velocity_m_s = vrx * nx + vry * ny;
    // Surface of i at the contact moves with v_i - r_i w_i t, that of j with v_j + r_j w_j t.
    g.tangential_velocity_m_s = vrx * tx + vry * ty - (ri * p.spin_rad_s[i] + rj * p.spin_rad_s[j]);
    g.relative_spin_rad_s = p.spin_rad_s[i] - p.spin_rad_s[j];
    g.time_step_s = dt;
    const ContactForce f = law_.evaluate(g, history_[k]);
    touching_[k] = g.overlap_m > 0 ? 1 : 0;
    fx = f.normal_N * nx + f.tangential_N * tx;
    fy = f.normal_N * ny + f.tangential_N * ty;
    // Lever arms to the contact point, r - overlap/2 (as LAMMPS pair granular).
    const double half_overlap = 0.5 * std::max(g.overlap_m, 0.0);
    torque_i = -(ri - half_overlap) * f.tangential_N + f.rolling_moment_Nm;
    torque_j = -(rj - half_overlap) * f.tangential_N - f.rolling_moment_Nm;
    return true;
  };

  double* const force_x = p.fx_N.data();
  double* const force_y = p.fy_N.data();
  double* const torque = p.torque_Nm.data();
  const auto n = static_cast<std::ptrdiff_t>(p.size());
  if (options_.threads <= 1) {
    // One thread: add each pair's force to its two grains as it is found. Every grain receives
    // its pairs in increasing pair order, the order of the per-grain sums below, so the result
    // is the same bit for bit as with several threads.
    std::fill(p.fx_N.begin(), p.fx_N.end(), 0.0);
    std::fill(p.fy_N.begin(), p.fy_N.end(), 0.0);
    std::fill(p.torque_Nm.begin(), p.torque_Nm.end(), 0.0);
    for (std::ptrdiff_t s = 0; s < pair_count; ++s) {
      const auto k = static_cast<std::size_t>(s);
      double fx, fy, torque_i, torque_j;
      if (!pair_force(k, fx, fy, torque_i, torque_j)) continue;
      const std::size_t i = pairs_[k].i, j = pairs_[k].j;
      force_x[i] += fx;
      force_y[i] += fy;
      torque[i] += torque_i;
      force_x[j] -= fx;
      force_y[j] -= fy;
      torque[j] += torque_j;
    }
  } else {
    parallel_for(pair_count, options_.threads, [&](std::size_t k) {
      if (!pair_force(k, pair_fx_[k], pair_fy_[k], pair_torque_i_[k], pair_torque_j_[k]))
        pair_fx_[k] = pair_fy_[k] = pair_torque_i_[k] = pair_torque_j_[k] = 0;
    });
    parallel_for(n, options_.threads, [&](std::size_t i) {
      double fx = 0, fy = 0, t = 0;
      for (std::uint32_t e = member_start_[i]; e < member_start_[i + 1]; ++e) {
        const std::uint32_t entry = member_entry_[e];
        const std::size_t k = entry >> 1;
        if ((entry & 1u) == 0) {
          fx += pair_fx_[k];
          fy += pair_fy_[k];
          t += pair_torque_i_[k];
        } else {
          fx -= pair_fx_[k];
          fy -= pair_fy_[k];
          t += pair_torque_j_[k];
        }
      }
      force_x[i] = fx;
      force_y[i] = fy;
      torque[i] = t;
    });
  }
  overlap_blow_up_pair_ = first_bad.load();

  WallForces w;
  for (const auto i : bottom_members_) {
    w.bottom_x_N += force_x[i];
    w.bottom_y_N += force_y[i];
  }
  for (const auto i : lid_members_) {
    w.lid_x_N += force_x[i];
    w.lid_y_N += force_y[i];
  }
  wall_forces_ = w;
}

void DemSystem::apply_particle_parts() {
  const std::size_t n = particles_.size();
  if (options_.threads <= 1) {
    for (const auto& part : particle_parts_) part->apply(particles_, 0, n);
    return;
  }
  // One contiguous range per thread; a part writes only its own grains.
  const auto ranges = static_cast<std::size_t>(options_.threads);
  parallel_for(options_.threads, options_.threads, [&](std::size_t r) {
    const std::size_t begin = n * r / ranges, end = n * (r + 1) / ranges;
    for (const auto& part : particle_parts_) part->apply(particles_, begin, end);
  });
}

void DemSystem::integrate_second_half() {
  Particles& p = particles_;
  const double dt = options_.time_step_s;
  const double half_dt = 0.5 * dt;
  double* const vx = p.vx_m_s.data();
  double* const vy = p.vy_m_s.data();
  double* const w = p.spin_rad_s.data();
  const double* const fx = p.fx_N.data();
  const double* const fy = p.fy_N.data();
  const double* const torque = p.torque_Nm.data();
  const double* const inv_m = inverse_mass_.data();
  const double* const inv_i = inverse_inertia_.data();
  const double* const x = p.x_m.data();
  const double* const y = p.y_m.data();
  // A NaN anywhere reaches the velocities of the grains it touches in this very step; a flag
  // finds it cheaply, the scan below names the grain.
  bool all_finite = true;
  for (const auto& run : flow_runs_) {
    // Not a structured binding: clang before 16 (clang-tidy) cannot capture one in a lambda or an
    // OpenMP region.
    const std::size_t begin = run.first;
    const std::size_t end = run.second;
    const auto count = static_cast<std::ptrdiff_t>(end - begin);
    // The same loop twice on purpose: one kept free of OpenMP for one thread. Sharing the body
    // as a lambda was tried (15 Dec 2026) and measured no faster: 2.41e7 against 2.50e7
    // particle-steps/s in one pair of runs, within this machine's ±3 % noise.
    if (options_.threads <= 1) {
      for (std::ptrdiff_t k = 0; k < count; ++k) {
        const auto i = begin + static_cast<std::size_t>(k);
        vx[i] += half_dt * fx[i] * inv_m[i];
        vy[i] += half_dt * fy[i] * inv_m[i];
        w[i] += half_dt * torque[i] * inv_i[i];
        all_finite = all_finite && std::isfinite(vx[i] + vy[i] + w[i] + x[i] + y[i]);
      }
    } else {
#pragma omp parallel for schedule(static) num_threads(options_.threads) reduction(&& : all_finite)
      for (std::ptrdiff_t k = 0; k < count; ++k) {
        const auto i = begin + static_cast<std::size_t>(k);
        vx[i] += half_dt * fx[i] * inv_m[i];
        vy[i] += half_dt * fy[i] * inv_m[i];
        w[i] += half_dt * torque[i] * inv_i[i];
        all_finite = all_finite && std::isfinite(vx[i] + vy[i] + w[i] + x[i] + y[i]);
      }
    }
  }
  non_finite_particle_ = npos;
  if (!all_finite)
    for (std::size_t i = 0; i < p.size() && non_finite_particle_ == npos; ++i)
      if (p.role[i] == Role::flow &&
          !std::isfinite(vx[i] + vy[i] + w[i] + p.x_m[i] + p.y_m[i]))
        non_finite_particle_ = i;
  if (drive_.lid_free && !lid_members_.empty()) {
    const double force = wall_forces_.lid_y_N - drive_.lid_load_N;
    lid_velocity_m_s_ += 0.5 * dt * force / drive_.lid_mass_kg;
    for (const auto k : lid_members_) p.vy_m_s[k] = lid_velocity_m_s_;
  } else {
    lid_velocity_m_s_ = 0;
  }
}

void DemSystem::check_blow_up() {
  const Particles& p = particles_;
  if (overlap_blow_up_pair_ != npos) {
    const auto& pr = pairs_[overlap_blow_up_pair_];
    const std::size_t i = p.role[pr.i] == Role::flow ? pr.i : pr.j;
    std::ostringstream what;
    double dx = p.x_m[pr.i] - p.x_m[pr.j];
    if (box_.periodic_x) dx -= box_.length_x_m * std::round(dx / box_.length_x_m);  // after the step: may be unwrapped
    const double dy = p.y_m[pr.i] - p.y_m[pr.j];
    const double overlap = p.radius_m[pr.i] + p.radius_m[pr.j] - std::sqrt(dx * dx + dy * dy);
    what << "overlap with particle " << (i == pr.i ? pr.j : pr.i) << " is "
         << overlap / std::min(p.radius_m[pr.i], p.radius_m[pr.j]) * 100
         << " % of the smaller radius, beyond the bound of " << options_.max_overlap_fraction * 100
         << " % (time step too large for the stiffness, or the load too high)";
    throw BlowUp(steps_, i, describe(steps_, i, p, what.str()));
  }
  if (non_finite_particle_ != npos)
    throw BlowUp(steps_, non_finite_particle_,
                 describe(steps_, non_finite_particle_, p, "position or velocity is not finite"));
}

}  // namespace rheo::sim
