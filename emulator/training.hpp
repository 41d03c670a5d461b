#pragma once
// The emulator's training data: the DEM runs of a store (kind "dem-shear-cell-2d", what `rheo
// simulate --db` and `rheo sweep` write), one training point per simulated rate, and which
// parameters are free (those that vary over the runs).
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "emulator/emulator.hpp"

namespace rheo::emulator {

struct TrainingSet {
  std::vector<TrainingPoint> points;
  std::vector<std::string> free;        // candidate parameters that vary, in candidate order
  std::map<std::string, double> fixed;  // the others, at their one value
  double particle_d_mm = 0, particle_density_kg_m3 = 0;
  std::size_t runs = 0;                            // DEM curves read
  std::size_t points_skipped = 0;                  // points without a finite ratio, SE or I
  std::string design;                              // the sweep's name, when the runs say
  std::map<std::string, double> seed_sd;           // pooled seed-to-seed SD of ratio and solid_fraction
  std::size_t seed_sd_groups = 0;                  // parameter sets with two or more seeds
  std::vector<double> rates_per_s;                 // the simulated rates (union over runs)
  std::vector<double> normal_stresses_Pa;          // the runs' normal stresses
  nlohmann::json dem;                              // the first run's strip and numerics (for suggested designs)
  std::vector<std::string> dem_software_versions;  // the builds that ran the DEM (read_training only)
};

// Reads every DEM run of `db_path`. Throws naming the file and the run when a record is malformed
// or the grains differ between runs (one emulator is one material).
TrainingSet read_training(const std::string& db_path);

// The same from records already parsed (tests): each pair is (parameters_json, result_json).
TrainingSet training_from_records(const std::vector<std::pair<nlohmann::json, nlohmann::json>>& records,
                                  const std::vector<std::int64_t>& ids, const std::string& source);

}  // namespace rheo::emulator
