#pragma once
// A predicted curve: one prepared strip sheared at each rate in turn (as the rig runs its speeds
// in sequence), and its record as JSON (parameters, seed, kappa, time step, points).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/shear_cell.hpp"

namespace rheo::sim {

struct Curve {
  std::vector<RatePoint> points;
  double kappa = 0;
  double time_step_s = 0;
  double critical_time_step_s = 0;
  std::string limiting_part;
  std::size_t flow_particles = 0, wall_particles = 0;
  double strip_length_mm = 0;
  double preparation_wall_s = 0, shear_wall_s = 0;
  std::uint64_t total_steps = 0;
};

Curve run_curve(const SimulationConfig& config, const std::vector<double>& rates_per_s,
                const ProgressSink& progress = {});

nlohmann::json parameters_json(const SimulationConfig& config);
nlohmann::json point_json(const RatePoint& point);
nlohmann::json curve_json(const SimulationConfig& config, const Curve& curve);

}  // namespace rheo::sim
