#pragma once
// LAMMPS inputs of the identical strip, generated from a prepared ShearCell: the same grains,
// positions and velocities (data file), the same contact law (pair granular hertz/material,
// mindlin/force, damping tsuji), walls, load, time step and rates, with the same strains per
// rate. Run with `lmp -in in.shear` inside the folder; bench/dem/lammps_report.cpp reads log.lammps
// back and sets it beside our run (bench/dem/run_lammps_comparison.sh does both).
#include <string>
#include <vector>

#include "sim/shear_cell.hpp"

namespace rheo::sim {

// The restitution to give LAMMPS 29 Sep 2021 `damping tsuji` so that its damping equals ours
// (it lacks the sqrt(2) of sim/contact_parts.cpp): solves alpha(e_L) = sqrt(2) alpha(e).
double lammps_tsuji_restitution(double restitution);

// The steps one rate of our run took: dropped before its record (transient and spin-up), and in all.
struct RateSteps {
  std::uint64_t transient = 0, total = 0;
};

// Writes strip.data, in.shear (all rates, the comparison) and in.bench (exactly bench_steps at the
// first rate, for throughput). Refuses parts LAMMPS 2021 cannot reproduce exactly (rolling
// resistance, PFC local damping). Each rate runs the protocol's transient and max-strain, or, when
// `like` gives one entry per rate, exactly the steps our run took there (its spin-up included), so
// that both engines drop and record the same strains. Returns the files written.
std::vector<std::string> write_lammps_inputs(const std::string& folder, const ShearCell& cell,
                                             const std::vector<double>& rates_per_s, std::uint64_t bench_steps = 2000,
                                             const std::vector<RateSteps>& like = {});

}  // namespace rheo::sim
