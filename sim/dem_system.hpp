#pragma once
// The integrator of the strip: grains, the neighbour list with the contact histories, and one
// step function whose phases are named (velocity Verlet, as LAMMPS's fix nve/sphere). Knows
// nothing of the shear test: the walls are boundaries (sim/boundary_motion.hpp) that ShearCell
// adds and drives (sim/shear_walls.hpp).
#include <array>
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/boundary_motion.hpp"
#include "sim/contact_law.hpp"
#include "sim/neighbour_grid.hpp"
#include "sim/particle_parts.hpp"
#include "sim/particles.hpp"
#include "sim/simd.hpp"

namespace rheo::sim {

// A run that lost physical meaning (an overlap beyond the bound, a non-finite value); names the
// step and the particle. No curve is printed after one.
class BlowUp : public std::runtime_error {
 public:
  BlowUp(std::uint64_t step, std::size_t particle, const std::string& what)
      : std::runtime_error(what), step_(step), particle_(particle) {}
  std::uint64_t step() const { return step_; }
  std::size_t particle() const { return particle_; }

 private:
  std::uint64_t step_;
  std::size_t particle_;
};

struct DemOptions {
  double time_step_s = 0;
  double skin_m = 0;
  double max_overlap_fraction = 0.05;
  int threads = 1;
  Simd simd = Simd::automatic;  // a level the CPU lacks is refused (std::invalid_argument)
};

class DemSystem {
 public:
  DemSystem(Particles particles, Box box, ContactLaw law, DemOptions options);

  void add_particle_part(ParticlePartPtr part) { particle_parts_.push_back(std::move(part)); }
  ParticlePart* particle_part(const std::string& name);
  // Grains that are not flowing stay where they are unless a boundary moves them.
  void add_boundary(BoundaryMotionPtr boundary) { boundaries_.push_back(std::move(boundary)); }

  // One time step (step_phases): half kick and drift, move_boundaries, find_neighbours (when
  // the largest displacement since the last build exceeds half the skin), the contact forces,
  // the particle parts, the second half kick; then kick_boundaries, check_blow_up.
  void step();

  Particles& particles() { return particles_; }
  const Particles& particles() const { return particles_; }
  const Box& box() const { return box_; }
  double time_step_s() const { return options_.time_step_s; }
  double time_s() const { return time_s_; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t neighbour_builds() const { return builds_; }
  const std::vector<PairIndex>& pairs() const { return pairs_; }
  // Whether the step evaluates the law with the fused kernel (paper_law_forces) or part by part.
  bool uses_fused_law() const { return paper_law_; }
  // The instruction set the fused kernel runs with (never automatic).
  Simd simd() const { return simd_; }
  bool touching(std::size_t pair) const { return touching_[pair] != 0; }
  ContactHistory history(std::size_t pair) const;
  const ContactLaw& law() const { return law_; }

 private:
  // The force on i of listed pair k (j gets the opposite) and the torques on both.
  struct PairForce {
    double fx_N, fy_N, torque_i_Nm, torque_j_Nm;
  };
  void step_phases(std::size_t thread, std::size_t threads);
  double kick_and_drift(std::size_t first, std::size_t last);
  double largest_boundary_displacement() const;
  void move_boundaries();
  void find_neighbours();
  void compute_contact_forces();
  bool pair_force(std::size_t k, PairForce& out);
  // The paper's law (ContactLaw::paper_law_only; with `rolling`, paper_law_with_rolling_eq16)
  // fused over pairs [begin, end), in blocks: with add_in_place the forces are added to the grains
  // in pair order, otherwise stored per pair.
  template <bool add_in_place, bool rolling>
  void paper_law_forces(std::size_t begin, std::size_t end);  // the dispatch on simd_
  // The kernel itself (inlined into the dispatch for the baseline and into each of the two below,
  // each compiled for its target).
  template <bool add_in_place, bool rolling>
  void paper_law_blocks(std::size_t begin, std::size_t end);
  template <bool add_in_place, bool rolling>
  void paper_law_blocks_avx2(std::size_t begin, std::size_t end);
  template <bool add_in_place, bool rolling>
  void paper_law_blocks_avx512(std::size_t begin, std::size_t end);
  template <bool add_in_place>
  void fused_law_forces(std::size_t begin, std::size_t end) {
    if (paper_rolling_)
      paper_law_forces<add_in_place, true>(begin, end);
    else
      paper_law_forces<add_in_place, false>(begin, end);
  }
  void add_pair_forces_in_pair_order();
  void store_pair_forces(std::size_t first, std::size_t last);
  void gather_pair_forces(std::size_t first, std::size_t last);
  void apply_particle_parts();
  bool kick(std::size_t first, std::size_t last);
  void find_non_finite();
  void kick_boundaries();
  void check_blow_up();
  void wrap_periodic();

  Particles particles_;
  Box box_;
  ContactLaw law_;
  DemOptions options_;
  std::vector<ParticlePartPtr> particle_parts_;
  std::vector<BoundaryMotionPtr> boundaries_;
  NeighbourGrid grid_;

  // Per listed pair, as arrays (the force kernel streams the few it needs): what does not change
  // while a pair stays listed (computed once per neighbour build), and the contact history.
  std::vector<PairIndex> pairs_;
  std::vector<double> touch_m_, radius_eff_m_, mass_eff_kg_, mass_eff_sqrt_, rolling_inertia_kgm2_;
  std::vector<double> tangential_force_N_, rolling_moment_Nm_;
  std::vector<std::array<double, 4>> history_extra_;
  bool paper_law_ = false;      // the fused kernel evaluates the law ...
  bool paper_rolling_ = false;  // ... with the rolling spring of Eq. 16 in it
  Simd simd_ = Simd::baseline;
  ContactLaw::PaperLawConstants paper_{};
  std::vector<PairForce> pair_forces_;  // with several threads: each pair's force, then gathered
  std::vector<std::uint8_t> touching_;
  // Per particle, the pairs it belongs to (CSR): entry = 2 * pair + (0 if it is i, 1 if j).
  std::vector<std::uint32_t> member_start_, member_entry_;
  std::vector<double> x_at_build_, y_at_build_;
  std::vector<double> inverse_mass_, inverse_inertia_;
  // Contiguous runs [begin, end) of flowing grains: the integration loops skip the walls without
  // a test per grain.
  std::vector<std::pair<std::size_t, std::size_t>> flow_runs_;
  std::vector<std::size_t> not_flowing_;     // moved by the boundaries, if at all
  std::vector<double> thread_largest_;       // per thread: largest squared displacement since the build
  std::vector<std::uint8_t> thread_finite_;  // per thread: all its grains finite

  double time_s_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t builds_ = 0;
  bool need_build_ = true;
  // First blow-up found in the last force evaluation: pair index, or npos.
  std::size_t overlap_blow_up_pair_ = static_cast<std::size_t>(-1);
  std::atomic<std::size_t> first_blow_up_{static_cast<std::size_t>(-1)};  // while forces are evaluated
  std::size_t non_finite_particle_ = static_cast<std::size_t>(-1);        // first flowing grain, or npos
};

}  // namespace rheo::sim
