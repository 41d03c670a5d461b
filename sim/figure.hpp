#pragma once
// Figures drawn by gnuplot (Debian gnuplot-nox) run as a subprocess on a generated script: the
// curve of `rheo simulate --plot` and the measured-versus-simulated figure of `rheo compare`
// (after the paper's Fig. 9), each written as PNG and SVG.
#include <string>
#include <vector>

#include "sim/compare.hpp"
#include "sim/shear_cell.hpp"

namespace rheo::sim {

// `path` names the figure; its extension (.png or .svg, or none) is replaced to write both.
// Returns the files written. Throws std::runtime_error when gnuplot fails.
std::vector<std::string> plot_simulated_curve(const std::string& path, const std::vector<RatePoint>& points,
                                              const std::string& title);
std::vector<std::string> plot_comparison(const std::string& path, const std::vector<MeasuredPoint>& measured,
                                         const std::vector<SimulatedPoint>& simulated, const Comparison& comparison);

}  // namespace rheo::sim
