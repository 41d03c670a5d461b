#pragma once
// The simulated shear cell after the paper's Table 2: a periodic strip (1/10 of the annulus by
// default) of polydisperse disks between two rough walls of glued grains; settled under gravity,
// compacted under the servo-loaded lid, then sheared by the bottom wall at v_x = rate * gap.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/dem_system.hpp"
#include "sim/material.hpp"
#include "sim/shear_walls.hpp"

namespace rheo::sim {

// One point of the predicted curve.
struct RatePoint {
  double gamma_dot_per_s = 0;  // nominal rate v_x / gap height (Eq. 4 of the rig)
  double tau_Pa = 0;           // shear stress on the lid, F_x / (L t)
  double sigma_Pa = 0;         // normal stress on the lid, F_y / (L t)
  double ratio = 0;            // tau / sigma (means over the recording window)
  double bottom_tau_Pa = 0;    // the same on the bottom wall (includes the bed's weight in sigma)
  double bottom_sigma_Pa = 0;
  // (tau_bottom - tau_lid) / tau_lid: the bed's momentum balance over the record. The lid is held in
  // x, so in a steady state both walls carry the same mean shear force; a difference beyond the
  // noise (a few % on a short record) is the bed still accelerating, whatever tau/sigma's running
  // mean says. Reported, not used by the steady criterion.
  double wall_shear_imbalance = 0;
  double wall_shear_imbalance_se = 0;  // its blocked standard error (relative to tau_lid)
  // False when the imbalance is beyond 3 SE and Protocol::balance_tolerance after the spin-up
  // limit; each record that failed the check was dropped as transient.
  bool momentum_balanced = true;
  std::uint64_t transient_steps = 0;  // steps dropped before the record (base transient + spin-up)
  double transient_strain = 0;
  double solid_fraction = 0;         // bulk, 3 mean diameters away from each wall
  double inertial_number = 0;        // I = gamma_dot_bulk d / sqrt(sigma / rho)
  double bulk_shear_rate_per_s = 0;  // from the velocity profile
  double band_width_mm = 0;
  double coordination = 0;
  double gap_height_mm = 0;  // mean over the recording window
  double wall_velocity_m_s = 0;
  double strain = 0;  // shear strain run at this rate (nominal)
  std::uint64_t steps = 0;
  bool steady = false;
  // Standard errors of the means above from the recording window, by blocking
  // (sim/block_average.hpp): tau/sigma from the lid's per-step forces averaged over bins of
  // Protocol::se_bin_strain, the solid fraction from its snapshots.
  double ratio_se = 0;
  double solid_fraction_se = 0;
  std::size_t independent_blocks = 0;  // blocks of the tau/sigma estimate
  std::size_t solid_fraction_blocks = 0;
  double ratio_block_strain = 0;  // strain spanned by one of those blocks
  bool se_plateau = false;        // the blocking criterion held (else se is a lower bound)
  double target_se = 0;           // Protocol::target_se of the run (0 = none)
  bool target_se_met = false;     // relative ratio_se < target_se, at a plateau
  // The blocking curve of tau/sigma: SE at each block size (as strain), to see the plateau.
  std::vector<double> ratio_se_block_strain, ratio_se_by_block;
  std::vector<double> profile_height_mm, profile_velocity_m_s;
};

// Progress lines for the operator ("settled", "rate 50 1/s: steady after ...").
using ProgressSink = std::function<void(const std::string&)>;

class ShearCell {
 public:
  // Validates, then builds the grains (seeded), the walls and the contact law; does not run.
  explicit ShearCell(const SimulationConfig& config, const std::string& source = "command line");

  void settle();   // gravity settling (settle_gravity_factor * g for settle_time_s)
  void compact();  // lid placed on the bed, servo on, compaction_time_s
  // Shears at the nominal rate until steady (or max_strain); the state carries on to the next.
  RatePoint shear(double gamma_dot_per_s, const ProgressSink& progress = {});
  // Exactly `steps` steps at the rate, for benchmarks: wall-clock and process CPU seconds (the CPU
  // time of all threads; on a shared machine the honest per-core figure for one thread).
  struct Timing {
    double wall_s = 0, cpu_s = 0;
  };
  Timing run_steps(double gamma_dot_per_s, std::uint64_t steps);

  double gap_height_m() const;   // lid centre line - bottom centre line - mean wall diameter
  double lid_stress_Pa() const;  // from the last force evaluation
  Vec2 lid_force_N() const;      // contact forces on the lid, from the last force evaluation
  Vec2 bottom_force_N() const;   // the same on the bottom wall
  double kappa() const { return kappa_; }
  double time_step_s() const { return dem_->time_step_s(); }
  const std::string& limiting_part() const { return limiting_part_; }
  double critical_time_step_s() const { return critical_step_s_; }
  std::size_t flow_particles() const { return flow_count_; }
  std::size_t wall_particles() const { return dem_->particles().size() - flow_count_; }
  double strip_length_m() const { return length_m_; }
  const SimulationConfig& config() const { return config_; }
  DemSystem& dem() { return *dem_; }
  const DemSystem& dem() const { return *dem_; }

 private:
  void start_flow_profile(double wall_velocity_m_s);
  void build();
  double stress_area_m2() const { return length_m_ * thickness_m_; }
  double bottom_line_m() const;
  double lid_line_m() const;

  SimulationConfig config_;
  std::unique_ptr<DemSystem> dem_;
  Gravity* gravity_ = nullptr;
  SlidingWall* bottom_wall_ = nullptr;  // owned by dem_
  LidServo* lid_ = nullptr;             // owned by dem_
  double length_m_ = 0, thickness_m_ = 0, wall_diameter_m_ = 0;
  double kappa_ = 0, critical_step_s_ = 0;
  double sheared_wall_velocity_m_s_ = 0;  // the bottom wall's speed of the last shear() (0 before the first)
  std::string limiting_part_;
  std::size_t flow_count_ = 0;
};

}  // namespace rheo::sim
