#pragma once
// The simulated curve a concealed-effect case's bed follows: τ/σ and the solid fraction against
// γ̇ at the normal stress it was simulated at (`rheo simulate --json`, or any curve of that shape).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rheo::prove {

struct CurvePoint {
  double gamma_dot_per_s = 0;
  double ratio = 0;           // τ/σ
  double solid_fraction = 0;  // 0 when the curve has none
};

struct BedCurve {
  std::string source;
  double sigma_Pa = 0;             // normal stress of the simulation
  std::vector<CurvePoint> points;  // sorted by rate, at least one

  // Linear in log γ̇ between points, held flat beyond the ends (the generator never asks far
  // outside: its designs keep the mapped rates near the simulated range).
  double ratio_at(double gamma_dot_per_s) const;
  // Solid fraction the same way; 1 when the curve has none (δ then stays at the rest height).
  double solid_fraction_at(double gamma_dot_per_s) const;
  double min_rate_per_s() const { return points.front().gamma_dot_per_s; }
  double max_rate_per_s() const { return points.back().gamma_dot_per_s; }
};

// Reads `rheo simulate --json` output (an object with "points", or a bare array of points with
// gamma_dot_per_s, ratio and optionally solid_fraction and sigma_Pa). The curve's σ is the
// median of the points' sigma_Pa, else parameters.cell."normal-stress-Pa", else `sigma_Pa` at the
// top level; a curve without any is refused (InputError naming `source`).
BedCurve bed_curve_from_json(const nlohmann::json& j, const std::string& source);
BedCurve read_bed_curve(const std::filesystem::path& file);

}  // namespace rheo::prove
