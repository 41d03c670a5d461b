#include "sim/dem_system.hpp"

#include <omp.h>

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

std::string describe(std::uint64_t step, std::size_t particle, const Particles& p, const std::string& what) {
  std::ostringstream out;
  out << "simulation blew up at step " << step << ", particle " << particle << " (x = " << p.x_m[particle] * 1e3
      << " mm, y = " << p.y_m[particle] * 1e3 << " mm): " << what;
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
    inverse_mass_[k] = 1.0 / particles_.mass_kg[k];
    inverse_inertia_[k] = 1.0 / particles_.inertia_kgm2[k];
    if (particles_.role[k] != Role::flow) not_flowing_.push_back(k);
    if (particles_.role[k] != Role::flow) continue;
    if (!flow_runs_.empty() && flow_runs_.back().second == k)
      flow_runs_.back().second = k + 1;
    else
      flow_runs_.emplace_back(k, k + 1);
  }
  if (!simd_supported(options_.simd))
    throw std::invalid_argument("DemSystem: this CPU cannot run the contact kernel with " + to_string(options_.simd));
  simd_ = options_.simd == Simd::automatic ? widest_simd() : options_.simd;
  paper_rolling_ = law_.paper_law_with_rolling_eq16();
  paper_law_ = law_.paper_law_only() || paper_rolling_;
  if (paper_law_) paper_ = law_.paper_law_constants();
}

ContactHistory DemSystem::history(std::size_t pair) const {
  ContactHistory h;
  h.tangential_force_N = tangential_force_N_[pair];
  h.rolling_moment_Nm = rolling_moment_Nm_[pair];
  h.extra = history_extra_[pair];
  return h;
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
  first_blow_up_.store(npos, std::memory_order_relaxed);
  const auto threads = static_cast<std::size_t>(std::max(1, options_.threads));
  thread_largest_.assign(threads, 0.0);
  thread_finite_.assign(threads, 1);
  if (threads == 1) {
    step_phases(0, 1);
  } else {
    // One parallel region per step: its threads meet at three barriers (positions moved, pair
    // forces found, the end), and only the neighbour rebuild runs on one of them.
#pragma omp parallel num_threads(options_.threads)
    step_phases(static_cast<std::size_t>(omp_get_thread_num()), static_cast<std::size_t>(omp_get_num_threads()));
  }
  overlap_blow_up_pair_ = first_blow_up_.load();
  non_finite_particle_ = npos;
  for (std::size_t t = 0; t < thread_finite_.size(); ++t)
    if (thread_finite_[t] == 0) find_non_finite();
  kick_boundaries();
  ++steps_;
  time_s_ += options_.time_step_s;
  check_blow_up();
}

// Thread `thread` of `threads` (0 of 1 without OpenMP): grains [n t / T, n (t+1) / T) and pairs
// [P t / T, P (t+1) / T) are its own. Every grain's and every pair's arithmetic is the same
// whatever the split, so the result does not depend on the number of threads.
void DemSystem::step_phases(std::size_t thread, std::size_t threads) {
  const std::size_t n = particles_.size();
  const std::size_t begin = n * thread / threads, end = n * (thread + 1) / threads;
  // 1. Half kick and drift of the own flowing grains, and how far they moved since the build;
  // thread 0 also moves the boundaries.
  double largest = kick_and_drift(begin, end);
  if (thread == 0) {
    move_boundaries();
    largest = std::max(largest, largest_boundary_displacement());
  }
  thread_largest_[thread] = largest;
  if (threads > 1) {
#pragma omp barrier
  }
  // 2. The neighbour list when the skin is used up (a max is exact: every thread decides alike).
  const double limit = 0.25 * options_.skin_m * options_.skin_m;  // (skin / 2)^2
  bool rebuild = need_build_;
  for (std::size_t t = 0; t < threads; ++t) rebuild = rebuild || thread_largest_[t] > limit;
  if (rebuild) {
    if (threads > 1) {
#pragma omp single
      find_neighbours();
    } else {
      find_neighbours();
    }
  }
  // 3. Contact forces of the own pairs.
  const std::size_t pair_count = pairs_.size();
  if (threads <= 1) {
    add_pair_forces_in_pair_order();
  } else {
    store_pair_forces(pair_count * thread / threads, pair_count * (thread + 1) / threads);
#pragma omp barrier
    gather_pair_forces(begin, end);
  }
  // 4. The own grains' particle parts and second half kick.
  for (const auto& part : particle_parts_) part->apply(particles_, begin, end);
  thread_finite_[thread] = kick(begin, end) ? 1 : 0;
}

double DemSystem::kick_and_drift(std::size_t first, std::size_t last) {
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
  const double* const x0 = x_at_build_.data();
  const double* const y0 = y_at_build_.data();
  double largest = 0;
  for (const auto& [run_begin, run_end] : flow_runs_) {
    const std::size_t b = std::max(run_begin, first), e = std::min(run_end, last);
    for (std::size_t i = b; i < e; ++i) {
      // Velocity Verlet (Swope et al. 1982), as LAMMPS fix nve/sphere: half kick, then drift.
      vx[i] += half_dt * fx[i] * inv_m[i];
      vy[i] += half_dt * fy[i] * inv_m[i];
      w[i] += half_dt * torque[i] * inv_i[i];
      x[i] += dt * vx[i];
      y[i] += dt * vy[i];
      largest = std::max(largest, (x[i] - x0[i]) * (x[i] - x0[i]) + (y[i] - y0[i]) * (y[i] - y0[i]));
    }
  }
  return largest;
}

double DemSystem::largest_boundary_displacement() const {
  const Particles& p = particles_;
  double largest = 0;
  for (const auto i : not_flowing_)
    largest = std::max(largest, (p.x_m[i] - x_at_build_[i]) * (p.x_m[i] - x_at_build_[i]) +
                                    (p.y_m[i] - y_at_build_[i]) * (p.y_m[i] - y_at_build_[i]));
  return largest;
}

bool DemSystem::kick(std::size_t first, std::size_t last) {
  Particles& p = particles_;
  const double half_dt = 0.5 * options_.time_step_s;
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
  // finds it cheaply, find_non_finite names the grain.
  bool all_finite = true;
  for (const auto& [run_begin, run_end] : flow_runs_) {
    const std::size_t b = std::max(run_begin, first), e = std::min(run_end, last);
    for (std::size_t i = b; i < e; ++i) {
      vx[i] += half_dt * fx[i] * inv_m[i];
      vy[i] += half_dt * fy[i] * inv_m[i];
      w[i] += half_dt * torque[i] * inv_i[i];
      all_finite = all_finite && std::isfinite(vx[i] + vy[i] + w[i] + x[i] + y[i]);
    }
  }
  return all_finite;
}

void DemSystem::find_non_finite() {
  const Particles& p = particles_;
  for (std::size_t i = 0; i < p.size() && non_finite_particle_ == npos; ++i)
    if (p.role[i] == Role::flow && !std::isfinite(p.vx_m_s[i] + p.vy_m_s[i] + p.spin_rad_s[i] + p.x_m[i] + p.y_m[i]))
      non_finite_particle_ = i;
}

void DemSystem::move_boundaries() {
  for (auto& boundary : boundaries_) boundary->drift(particles_, options_.time_step_s);
}

void DemSystem::kick_boundaries() {
  for (auto& boundary : boundaries_) boundary->kick(particles_, options_.time_step_s);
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
  const std::size_t count = fresh.size();
  std::vector<double> tangential(count, 0.0), rolling(count, 0.0);
  std::vector<std::array<double, 4>> extra(count, std::array<double, 4>{});
  std::vector<std::uint8_t> carried_touching(count, 0);
  std::size_t old = 0;
  for (std::size_t k = 0; k < count; ++k) {
    while (old < pairs_.size() &&
           (pairs_[old].i < fresh[k].i || (pairs_[old].i == fresh[k].i && pairs_[old].j < fresh[k].j)))
      ++old;
    if (old < pairs_.size() && pairs_[old].i == fresh[k].i && pairs_[old].j == fresh[k].j) {
      tangential[k] = tangential_force_N_[old];
      rolling[k] = rolling_moment_Nm_[old];
      extra[k] = history_extra_[old];
      carried_touching[k] = touching_[old];
    }
  }
  pairs_ = std::move(fresh);
  tangential_force_N_ = std::move(tangential);
  rolling_moment_Nm_ = std::move(rolling);
  history_extra_ = std::move(extra);
  touching_ = std::move(carried_touching);
  touch_m_.resize(count);
  radius_eff_m_.resize(count);
  mass_eff_kg_.resize(count);
  mass_eff_sqrt_.resize(count);
  rolling_inertia_kgm2_.resize(count);
  const Particles& p = particles_;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = pairs_[k].i, j = pairs_[k].j;
    const double ri = p.radius_m[i], rj = p.radius_m[j], mi = p.mass_kg[i], mj = p.mass_kg[j];
    touch_m_[k] = ri + rj;
    radius_eff_m_[k] = ri * rj / (ri + rj);
    mass_eff_kg_[k] = mi * mj / (mi + mj);
    mass_eff_sqrt_[k] = std::sqrt(mass_eff_kg_[k]);
    rolling_inertia_kgm2_[k] =
        1.0 / (1.0 / (p.inertia_kgm2[i] + mi * ri * ri) + 1.0 / (p.inertia_kgm2[j] + mj * rj * rj));
  }
  pair_forces_.assign(count, PairForce{0, 0, 0, 0});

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

// The contact of listed pair k at the current positions and velocities: its geometry, the law,
// the force on i and the torques; false for a pair that does not touch (and has no range), which
// then carries nothing. An overlap beyond the bound is noted, for check_blow_up after the step.
inline __attribute__((always_inline)) bool DemSystem::pair_force(std::size_t k, PairForce& out) {
  const Particles& p = particles_;
  const std::size_t i = pairs_[k].i, j = pairs_[k].j;
  const double length = box_.length_x_m;
  const double dx = box_.periodic_x ? periodic_dx(p.x_m[i] - p.x_m[j], length, 0.5 * length) : p.x_m[i] - p.x_m[j];
  const double dy = p.y_m[i] - p.y_m[j];
  const double r2 = dx * dx + dy * dy;
  const double ri = p.radius_m[i], rj = p.radius_m[j];
  const double touch = touch_m_[k];
  if (!law_.has_range() && r2 >= touch * touch) {
    // The history of a pair that was not touching is already zero.
    if (touching_[k] != 0) {
      touching_[k] = 0;
      tangential_force_N_[k] = rolling_moment_Nm_[k] = 0;
      history_extra_[k] = std::array<double, 4>{};
    }
    return false;
  }
  const double r = std::sqrt(r2);
  const double inverse_r = 1.0 / r;
  const double nx = dx * inverse_r, ny = dy * inverse_r;
  const double tx = -ny, ty = nx;
  ContactGeometry g;
  g.overlap_m = touch - r;
  if (g.overlap_m > options_.max_overlap_fraction * std::min(ri, rj)) keep_smallest(first_blow_up_, k);
  g.radius_eff_m = radius_eff_m_[k];
  g.mass_eff_kg = mass_eff_kg_[k];
  g.mass_eff_sqrt = mass_eff_sqrt_[k];
  g.rolling_inertia_kgm2 = rolling_inertia_kgm2_[k];
  const double vrx = p.vx_m_s[i] - p.vx_m_s[j], vry = p.vy_m_s[i] - p.vy_m_s[j];
  g.normal_velocity_m_s = vrx * nx + vry * ny;
  // Surface of i at the contact moves with v_i - r_i w_i t, that of j with v_j + r_j w_j t.
  g.tangential_velocity_m_s = vrx * tx + vry * ty - (ri * p.spin_rad_s[i] + rj * p.spin_rad_s[j]);
  g.relative_spin_rad_s = p.spin_rad_s[i] - p.spin_rad_s[j];
  g.time_step_s = options_.time_step_s;
  ContactHistory h;
  h.tangential_force_N = tangential_force_N_[k];
  h.rolling_moment_Nm = rolling_moment_Nm_[k];
  if (law_.uses_extra_history()) h.extra = history_extra_[k];
  const ContactForce f = law_.evaluate(g, h);
  tangential_force_N_[k] = h.tangential_force_N;
  rolling_moment_Nm_[k] = h.rolling_moment_Nm;
  if (law_.uses_extra_history()) history_extra_[k] = h.extra;
  touching_[k] = g.overlap_m > 0 ? 1 : 0;
  out.fx_N = f.normal_N * nx + f.tangential_N * tx;
  out.fy_N = f.normal_N * ny + f.tangential_N * ty;
  // Lever arms to the contact point, r - overlap/2 (as LAMMPS pair granular).
  const double half_overlap = 0.5 * std::max(g.overlap_m, 0.0);
  out.torque_i_Nm = -(ri - half_overlap) * f.tangential_N + f.rolling_moment_Nm;
  out.torque_j_Nm = -(rj - half_overlap) * f.tangential_N - f.rolling_moment_Nm;
  return true;
}

// The paper's four parts (sim/contact_parts.hpp: HertzNormal, TsujiDamping, MindlinTangential,
// CoulombFriction) fused, operation for operation as their apply() so that the results are the
// same bit for bit. A block of pairs goes through four loops: the distances of all listed pairs,
// the list of those that touch (so that the law itself has no branch a random packing would
// mispredict), the law on that list as straight-line arithmetic with selects (which the compiler
// vectorises: two square roots and a division per contact), and the forces added in pair order.
// With `rolling`, RollingSlipEq16 follows the four, operation for operation as its apply() too.
template <bool add_in_place, bool rolling>
[[gnu::always_inline]] inline void DemSystem::paper_law_blocks(std::size_t begin, std::size_t end) {
  constexpr std::size_t block = 64;
  Particles& p = particles_;
  const double* const x = p.x_m.data();
  const double* const y = p.y_m.data();
  const double* const vx = p.vx_m_s.data();
  const double* const vy = p.vy_m_s.data();
  const double* const spin = p.spin_rad_s.data();
  const double* const radius = p.radius_m.data();
  double* const force_x = p.fx_N.data();
  double* const force_y = p.fy_N.data();
  double* const torque = p.torque_Nm.data();
  const PairIndex* const pairs = pairs_.data();
  const double* const touch_m = touch_m_.data();
  double* const tangential_history = tangential_force_N_.data();
  double* const rolling_history = rolling_moment_Nm_.data();
  std::uint8_t* const touching = touching_.data();
  const double length = box_.length_x_m, half = 0.5 * length;
  const bool periodic = box_.periodic_x;
  const double dt = options_.time_step_s, max_overlap = options_.max_overlap_fraction;
  const ContactLaw::PaperLawConstants law = paper_;

  alignas(64) double dx_b[block], dy_b[block], r2_b[block], touch_b[block];
  alignas(64) double ri_b[block], rj_b[block], radius_eff_b[block], mass_sqrt_b[block];
  alignas(64) double vn_x_b[block], vn_y_b[block], spin_sum_b[block], history_b[block];
  alignas(64) double fx_b[block], fy_b[block], torque_i_b[block], torque_j_b[block];
  // Flags as doubles (1 or 0): a loop of one element width is what the compiler vectorises.
  alignas(64) double bad_b[block], touch_now_b[block];
  alignas(64) double spin_difference_b[block], rolling_b[block];
  std::uint32_t contact_b[block];
  for (std::size_t start = begin; start < end; start += block) {
    const std::size_t n = std::min(block, end - start);
    // 1. Distances (minimum image in x).
    for (std::size_t m = 0; m < n; ++m) {
      const PairIndex pr = pairs[start + m];
      double dx = x[pr.i] - x[pr.j];
      if (periodic) dx = dx > half ? dx - length : (dx < -half ? dx + length : dx);
      dx_b[m] = dx;
      dy_b[m] = y[pr.i] - y[pr.j];
      r2_b[m] = dx * dx + dy_b[m] * dy_b[m];
    }
    // 2. The pairs that touch, in pair order; a pair that does not loses its history.
    std::size_t contacts = 0;
    for (std::size_t m = 0; m < n; ++m) {
      const std::size_t k = start + m;
      const bool candidate = r2_b[m] < touch_m[k] * touch_m[k];
      contact_b[contacts] = static_cast<std::uint32_t>(m);
      contacts += candidate ? 1 : 0;
      if (!candidate) {
        tangential_history[k] = 0;
        if constexpr (rolling) rolling_history[k] = 0;
        touching[k] = 0;
        if constexpr (!add_in_place) pair_forces_[k] = PairForce{0, 0, 0, 0};
      }
    }
    // 3. Gather what the law reads of each contact.
    for (std::size_t c = 0; c < contacts; ++c) {
      const std::size_t m = contact_b[c], k = start + m;
      const PairIndex pr = pairs[k];
      dx_b[c] = dx_b[m];
      dy_b[c] = dy_b[m];
      r2_b[c] = r2_b[m];
      touch_b[c] = touch_m[k];
      ri_b[c] = radius[pr.i];
      rj_b[c] = radius[pr.j];
      radius_eff_b[c] = radius_eff_m_[k];
      mass_sqrt_b[c] = mass_eff_sqrt_[k];
      vn_x_b[c] = vx[pr.i] - vx[pr.j];
      vn_y_b[c] = vy[pr.i] - vy[pr.j];
      spin_sum_b[c] = radius[pr.i] * spin[pr.i] + radius[pr.j] * spin[pr.j];
      history_b[c] = tangential_history[k];
      if constexpr (rolling) {
        spin_difference_b[c] = spin[pr.i] - spin[pr.j];
        rolling_b[c] = rolling_history[k];
      }
    }
    // 4. The law: no branch, every contact alike (an overlap <= 0 after the square root gives
    // zero force and history, as ContactLaw::evaluate).
#pragma GCC ivdep
    for (std::size_t c = 0; c < contacts; ++c) {
      const double r = std::sqrt(r2_b[c]);
      const double inverse_r = 1.0 / r;
      const double nx = dx_b[c] * inverse_r, ny = dy_b[c] * inverse_r;
      const double overlap = touch_b[c] - r;
      const bool pressed = overlap > 0;
      const double ri = ri_b[c], rj = rj_b[c];
      bad_b[c] = overlap > max_overlap * std::min(ri, rj) ? 1.0 : 0.0;
      touch_now_b[c] = pressed ? 1.0 : 0.0;
      const double vn = vn_x_b[c] * nx + vn_y_b[c] * ny;
      const double vt = vn_x_b[c] * -ny + vn_y_b[c] * nx - spin_sum_b[c];
      // Hertz (1882): F = 4/3 E* sqrt(R*) d^{3/2}, a = sqrt(R* d).
      const double a = std::sqrt(radius_eff_b[c] * (pressed ? overlap : 0.0));
      const double elastic = law.hertz_Pa * a * overlap;
      // Tsuji damping as LAMMPS (with the sqrt(2)): eta = sqrt(2) alpha sqrt(m* 4/3 E* a).
      const double eta = law.damping_sqrt_Pa * mass_sqrt_b[c] * std::sqrt(a);
      const double normal = elastic + -eta * vn;
      // Mindlin (1949), incremental: dF_t = -8 G* a v_t dt.
      const double spring = history_b[c] - law.mindlin_Pa * a * vt * dt;
      // Coulomb (the paper's Eq. 15): |F_t| <= mu |F_n|, the spring cut back to the limit.
      const double limit = law.friction * std::abs(normal);
      const double limited = std::copysign(limit, spring);
      const double tangential_raw = std::abs(spring) > limit ? limited : spring;
      const double tangential = pressed ? tangential_raw : 0.0;
      const double normal_force = pressed ? normal : 0.0;
      history_b[c] = tangential;
      fx_b[c] = normal_force * nx + tangential * -ny;
      fy_b[c] = normal_force * ny + tangential * nx;
      // Lever arms to the contact point, r - overlap/2 (as LAMMPS pair granular).
      const double half_overlap = 0.5 * (pressed ? overlap : 0.0);
      double moment = 0.0;
      if constexpr (rolling) {
        // The paper's Eq. 16 in our reading (RollingSlipEq16): a rolling spring k_r = 8 G* a R*^2
        // loaded by the relative spin, slipping at mu_rol R* |F_n|.
        const double k_r = law.rolling_Pa * a * radius_eff_b[c] * radius_eff_b[c];
        const double rolling_limit = law.rolling_friction * radius_eff_b[c] * std::abs(normal);
        const double rolling_spring = rolling_b[c] - k_r * spin_difference_b[c] * dt;
        const double rolling_limited = std::copysign(rolling_limit, rolling_spring);
        const double held = std::abs(rolling_spring) > rolling_limit ? rolling_limited : rolling_spring;
        rolling_b[c] = pressed ? held : 0.0;
        moment = 0.0 + rolling_b[c];
      }
      torque_i_b[c] = -(ri - half_overlap) * tangential + moment;
      torque_j_b[c] = -(rj - half_overlap) * tangential - moment;
    }
    // 5. Results in pair order.
    for (std::size_t c = 0; c < contacts; ++c) {
      const std::size_t k = start + contact_b[c];
      tangential_history[k] = history_b[c];
      if constexpr (rolling) rolling_history[k] = rolling_b[c];
      touching[k] = touch_now_b[c] != 0 ? 1 : 0;
      if (bad_b[c] != 0) keep_smallest(first_blow_up_, k);
      if constexpr (add_in_place) {
        const PairIndex pr = pairs[k];
        force_x[pr.i] += fx_b[c];
        force_y[pr.i] += fy_b[c];
        torque[pr.i] += torque_i_b[c];
        force_x[pr.j] -= fx_b[c];
        force_y[pr.j] -= fy_b[c];
        torque[pr.j] += torque_j_b[c];
      } else {
        pair_forces_[k] = PairForce{fx_b[c], fy_b[c], torque_i_b[c], torque_j_b[c]};
      }
    }
  }
}

// The kernel compiled three times, for the baseline and for AVX2 and AVX-512F (the law's loop is
// vectorised four and eight doubles wide there instead of two): the target attribute makes GCC
// compile the inlined body for that instruction set, and paper_law_forces picks one by simd_.
// Elsewhere than x86-64 there is no such target, and both are the baseline (simd_supported
// refuses them there anyway).
#if defined(__x86_64__)
#define RHEO_KERNEL_TARGET(isa) __attribute__((target(isa)))
#else
#define RHEO_KERNEL_TARGET(isa)
#endif
template <bool add_in_place, bool rolling>
RHEO_KERNEL_TARGET("avx2")
void DemSystem::paper_law_blocks_avx2(std::size_t begin, std::size_t end) {
  paper_law_blocks<add_in_place, rolling>(begin, end);
}
template <bool add_in_place, bool rolling>
RHEO_KERNEL_TARGET("avx512f")
void DemSystem::paper_law_blocks_avx512(std::size_t begin, std::size_t end) {
  paper_law_blocks<add_in_place, rolling>(begin, end);
}
#undef RHEO_KERNEL_TARGET

template <bool add_in_place, bool rolling>
void DemSystem::paper_law_forces(std::size_t begin, std::size_t end) {
  switch (simd_) {
    case Simd::avx512:
      paper_law_blocks_avx512<add_in_place, rolling>(begin, end);
      return;
    case Simd::avx2:
      paper_law_blocks_avx2<add_in_place, rolling>(begin, end);
      return;
    case Simd::automatic:
    case Simd::baseline:
      paper_law_blocks<add_in_place, rolling>(begin, end);
      return;
  }
}

// The first evaluation, before the first step (the step itself evaluates in step_phases).
void DemSystem::compute_contact_forces() {
  first_blow_up_.store(npos, std::memory_order_relaxed);
  if (options_.threads <= 1) {
    add_pair_forces_in_pair_order();
  } else {
    store_pair_forces(0, pairs_.size());
    gather_pair_forces(0, particles_.size());
  }
  overlap_blow_up_pair_ = first_blow_up_.load();
}

// One thread: each pair's force is added to its two grains as it is found. Every grain receives
// its pairs in increasing pair order, the order of the per-grain sums of gather_pair_forces, so
// the result is the same bit for bit as with several threads.
void DemSystem::add_pair_forces_in_pair_order() {
  Particles& p = particles_;
  double* const force_x = p.fx_N.data();
  double* const force_y = p.fy_N.data();
  double* const torque = p.torque_Nm.data();
  std::fill(p.fx_N.begin(), p.fx_N.end(), 0.0);
  std::fill(p.fy_N.begin(), p.fy_N.end(), 0.0);
  std::fill(p.torque_Nm.begin(), p.torque_Nm.end(), 0.0);
  const std::size_t pair_count = pairs_.size();
  if (paper_law_) {
    fused_law_forces<true>(0, pair_count);
    return;
  }
  for (std::size_t k = 0; k < pair_count; ++k) {
    PairForce f;
    if (!pair_force(k, f)) continue;
    const std::size_t i = pairs_[k].i, j = pairs_[k].j;
    force_x[i] += f.fx_N;
    force_y[i] += f.fy_N;
    torque[i] += f.torque_i_Nm;
    force_x[j] -= f.fx_N;
    force_y[j] -= f.fy_N;
    torque[j] += f.torque_j_Nm;
  }
}

// Several threads, the first half: every pair's force into its own slot (pairs [first, last)).
void DemSystem::store_pair_forces(std::size_t first, std::size_t last) {
  if (paper_law_) {
    fused_law_forces<false>(first, last);
    return;
  }
  for (std::size_t k = first; k < last; ++k)
    if (!pair_force(k, pair_forces_[k])) pair_forces_[k] = PairForce{0, 0, 0, 0};
}

// The second half, once every pair is stored: each grain of [first, last) sums its pairs (CSR
// list, in increasing pair order). No two threads write the same place.
void DemSystem::gather_pair_forces(std::size_t first, std::size_t last) {
  Particles& p = particles_;
  double* const force_x = p.fx_N.data();
  double* const force_y = p.fy_N.data();
  double* const torque = p.torque_Nm.data();
  for (std::size_t i = first; i < last; ++i) {
    double fx = 0, fy = 0, t = 0;
    for (std::uint32_t e = member_start_[i]; e < member_start_[i + 1]; ++e) {
      const std::uint32_t entry = member_entry_[e];
      const PairForce& f = pair_forces_[entry >> 1];
      if ((entry & 1u) == 0) {
        fx += f.fx_N;
        fy += f.fy_N;
        t += f.torque_i_Nm;
      } else {
        fx -= f.fx_N;
        fy -= f.fy_N;
        t += f.torque_j_Nm;
      }
    }
    force_x[i] = fx;
    force_y[i] = fy;
    torque[i] = t;
  }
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
