#pragma once
// A reduced measurement beside a simulated curve (the paper's Fig. 9): the simulated tau/sigma is
// interpolated at each measured rate, linearly in log(gamma_dot), and the agreement is summed up
// as R^2 and RMSE of tau/sigma.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace rheo::sim {

struct MeasuredPoint {
  std::string material;
  double moisture_pct = 0;
  double gamma_dot_per_s = 0;
  double ratio = 0;
  double ratio_sd = 0;
  int n_reps = 0;
};

struct SimulatedPoint {
  double gamma_dot_per_s = 0;
  double ratio = 0;
  // Standard error of ratio from blocking the recording window (`rheo simulate` since the SE
  // fields, docs/dem.md); absent in older files, which then read as nullopt.
  std::optional<double> ratio_se;
};

struct ComparedPoint {
  MeasuredPoint measured;
  double simulated_ratio = 0;
  double residual = 0;  // measured - simulated
};

struct Comparison {
  std::vector<ComparedPoint> points;  // measured points inside the simulated rate range
  std::size_t outside_range = 0;      // measured points left out (no extrapolation)
  double r_squared = 0;               // 1 - SS_res / SS_tot over the compared points
  double rmse = 0;
};

// Parse the JSON of `rheo reduce --json` and of `rheo simulate --json` (an object with "points" or
// a bare array); `source` names the file in errors.
std::vector<MeasuredPoint> measured_points(const nlohmann::json& j, const std::string& source);
std::vector<SimulatedPoint> simulated_points(const nlohmann::json& j, const std::string& source);

// Linear in log(gamma_dot) between the neighbouring simulated rates; nullopt outside.
std::optional<double> interpolate_ratio(const std::vector<SimulatedPoint>& curve, double gamma_dot);
Comparison compare(const std::vector<MeasuredPoint>& measured, std::vector<SimulatedPoint> simulated);

}  // namespace rheo::sim
