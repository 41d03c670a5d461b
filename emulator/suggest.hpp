#pragma once
// Where to run the DEM next: the parameter sets where an emulator is least sure of tau/sigma,
// spread over its box, and the sweep design (design = "points", docs/sweep.md) that runs them.
// Deterministic from the emulator and the seed, so that every MPI rank and every repetition of
// `rheo sweep --refine` plans the same runs.
#include <cstdint>
#include <string>
#include <vector>

#include "emulator/emulator.hpp"

namespace rheo::emulator {

struct SuggestOptions {
  int runs = 8;                          // how many parameter sets
  std::uint64_t seed = 1;                // of the random candidates
  std::vector<std::uint64_t> dem_seeds;  // of the new runs; empty: 1000 + seed
  std::string name;                      // of the design; empty: "refine " + the training design's name
};

struct SuggestedPoint {
  std::vector<double> inputs;  // one value per emulator input, in inputs() order, in their units
  double ratio_sd = 0;         // mean predictive SD of tau/sigma over the training range of log I
};

// At most options.runs points, least sure first (fewer when the box is too crowded to keep them
// 0.15 of its side apart). Throws std::invalid_argument when options.runs < 1.
std::vector<SuggestedPoint> suggest_points(const Emulator& e, const SuggestOptions& options);

// The sweep design of those points: the training runs' rates, normal stresses and [numerics], one
// [[point]] per suggestion. emulator_label (the emulator's path) is named in its header comment.
std::string suggested_design_toml(const Emulator& e, const std::string& emulator_label, const SuggestOptions& options,
                                  const std::vector<SuggestedPoint>& points);

}  // namespace rheo::emulator
