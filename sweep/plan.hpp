#pragma once
// The runs of a sweep: every design point at every normal stress with every DEM seed, each a
// complete sim::SimulationConfig built exactly as `rheo simulate` builds one (material file,
// then the named overrides), and the identity by which a run already stored is recognised.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/material.hpp"
#include "sweep/design.hpp"

namespace rheo::sweep {

struct PlannedRun {
  std::size_t index = 0;  // position in the sweep (point-major, then sigma_n, then seed)
  int point = 0;          // design point, 0-based
  double normal_stress_Pa = 0;
  std::uint64_t dem_seed = 0;
  std::vector<double> free_values;  // in design.free order
  sim::SimulationConfig config;
  nlohmann::json parameters;  // sim::parameters_json(config) plus the "sweep" block: what is stored
  std::string identity;       // run_identity(parameters)
};

struct Plan {
  Design design;
  std::vector<double> rates_per_s;
  std::vector<PlannedRun> runs;
};

// Everything the runs share before the design is applied: the material file's config (or the
// defaults when `material_file` is empty), the strip length to use when neither the file nor the
// design sets one (the rig profile's, as `rheo simulate` does), and options from the command line
// that win over the design ([numerics] threads).
struct PlanBase {
  std::string material_file;
  double default_strip_length_mm = 0;
  std::optional<int> threads;
};

// Builds and validates every run before any is started: a bad value anywhere in the design is
// reported before the first DEM step, naming the design file and the point.
Plan plan_sweep(const Design& design, const PlanBase& base);

// What makes two stored DEM runs the same run: their parameters without the "sweep" block (which
// sweep asked for it is not part of it) and without numerics.threads (a run is bit-for-bit the
// same for any number of threads, docs/dem.md), and the rates in the order they were sheared, as
// canonical JSON text.
std::string run_identity(nlohmann::json parameters, const std::vector<double>& rates_per_s);
// The identity of a stored simulation record of kind "dem-shear-cell-2d" (its rates are those of
// its result's points), or "" when the record is not such a run.
std::string stored_run_identity(const std::string& kind, const std::string& parameters_json,
                                const std::string& result_json);

// The "sweep" block stored in a run's parameters: {name, point, design_sha256, free}.
nlohmann::json sweep_block(const Design& design, const PlannedRun& run);

}  // namespace rheo::sweep
