#pragma once
// The simulation side of `rheo diagnose`: curves read from `rheo simulate --json` files, or made
// by the DEM from a material file at the recordings' normal stress and rate range and kept in the
// store by a hash of every parameter, so that a second diagnosis costs nothing.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"
#include "sim/material.hpp"
#include "store/store.hpp"

namespace rheo::app {

std::vector<diagnose::SimulatedCurve> curves_from_files(const std::vector<std::string>& paths);

struct DemRequest {
  std::string material_file;
  std::string profile;                             // rig profile id or file (strip length)
  double sigma_Pa = 0;                             // the normal stress to simulate at
  double rate_low_per_s = 0, rate_high_per_s = 0;  // the range the curve must cover (mapped)
  int rates = 6;
  std::optional<int> particles, threads;
  std::optional<double> strip_length_mm;  // default: one tenth of the annulus
  std::optional<std::uint64_t> seed;
  // A change to the material file's configuration after the fields above (the DEM confirmation
  // adds a contact part with its parameters): it is part of the cache key through the parameters.
  std::function<void(sim::SimulationConfig&)> adjust;
};

// Runs (or finds in `db`) the DEM curve; progress lines go to `say`.
diagnose::SimulatedCurve dem_curve(const DemRequest& request, store::Store* db,
                                   const std::function<void(const std::string&)>& say);
// The same, as the whole `rheo simulate --json` record (coordination, solid fraction, parameters).
nlohmann::json dem_curve_json(const DemRequest& request, store::Store* db,
                              const std::function<void(const std::string&)>& say);

}  // namespace rheo::app
