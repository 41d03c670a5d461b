#pragma once
// A sweep's design file (docs/sweep.md): which parameters are free and over which ranges, the
// rates and normal stresses every point is sheared at, the DEM seeds, and the space-filling design
// (Sobol, Latin hypercube or explicit points), plus overrides of the material file's settings.
// Reading it refuses anything unexpected, naming the file, the line, the key and what was wanted.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/config_options.hpp"

namespace rheo::sweep {

enum class DesignKind { sobol, lhs, points };

struct FreeParameter {
  std::string name;  // an option name without "--": "mu", "mu-rol", "damping"
  double low = 0, high = 0;
};

struct Design {
  std::string source;  // the path it was read from
  std::string sha256;  // of the file's bytes: which design a stored run came from
  std::string name;
  DesignKind kind = DesignKind::sobol;
  int point_count = 0;  // sobol/lhs: as asked; points: the [[point]] rows
  std::uint64_t seed = 0;
  std::vector<std::uint64_t> dem_seeds;
  std::vector<double> rates_per_s;
  std::vector<double> normal_stresses_Pa;
  sim::ConfigOverrides overrides;  // [numerics]
  std::vector<FreeParameter> free;
  // points design: the [[point]] rows, one value per free parameter in `free` order.
  std::vector<std::vector<double>> explicit_points;
};

Design read_design_file(const std::string& path);
Design parse_design(const std::string& toml_text, const std::string& source_name);

std::string_view to_string(DesignKind kind);

// The design's points in parameter units: row k, column j = free[j] at point k.
std::vector<std::vector<double>> design_points(const Design& design);

}  // namespace rheo::sweep
