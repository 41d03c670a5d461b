#include "app/emulator_curve.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "sim/material_file.hpp"

namespace rheo::app {

diagnose::SimulatedCurve emulator_curve(const emulator::Emulator& e, const EmulatorCurveRequest& r,
                                        const std::string& source) {
  diagnose::SimulatedCurve c;
  c.source = source;
  c.sigma_Pa = r.sigma_Pa;
  c.particle_d_mm = e.particle_d_mm;
  c.particle_density_kg_m3 = e.particle_density_kg_m3;
  std::vector<double> x(e.inputs().size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const auto& in = e.inputs()[k];
    if (in.name == emulator::log_inertial_number) continue;
    if (in.name == "normal-stress-Pa") {
      x[k] = r.sigma_Pa;
      continue;
    }
    const auto it = r.parameters.find(in.name);
    if (it == r.parameters.end())
      throw std::runtime_error(fmt::format("{}: no value for the emulator's free parameter '{}'", source, in.name));
    if (it->second < in.low - 1e-9 || it->second > in.high + 1e-9)
      throw std::runtime_error(fmt::format("{}: {} = {:g} lies outside the emulator's range [{:g}, {:g}]", source,
                                           in.name, it->second, in.low, in.high));
    x[k] = it->second;
  }
  const auto li = *e.input_index(emulator::log_inertial_number);
  // Log-spaced rates a little beyond the range, so that the baseline never extrapolates.
  const double lo = r.rate_low_per_s / 1.15, hi = r.rate_high_per_s * 1.15;
  for (int k = 0; k < r.rates; ++k) {
    const double g = lo * std::pow(hi / lo, static_cast<double>(k) / (r.rates - 1));
    // I = γ̇ d √(ρ_p/σ) (GDR MiDi 2004).
    x[li] = std::log10(g * e.particle_d_mm * 1e-3 * std::sqrt(e.particle_density_kg_m3 / r.sigma_Pa));
    const auto p = e.predict(x);
    c.points.push_back({g, p.ratio.mean, p.ratio.sd, p.solid_fraction.mean});
  }
  return c;
}

std::map<std::string, double> parameters_from_calibration(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the calibration", path));
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: not JSON: {}", path, e.what()));
  }
  if (!j.is_object() || !j.contains("parameters") || !j["parameters"].is_object())
    throw std::runtime_error(
        fmt::format("{}: expected the JSON of rheo calibrate --json (an object with \"parameters\")", path));
  std::map<std::string, double> out;
  for (const auto& [name, p] : j["parameters"].items()) {
    if (!p.contains("value") || !p["value"].is_number())
      throw std::runtime_error(fmt::format("{}: parameters.{}.value: expected a number", path, name));
    out[name] = p["value"].get<double>();
  }
  if (j.contains("held") && j["held"].is_object())
    for (const auto& [name, v] : j["held"].items()) out[name] = v.get<double>();
  return out;
}

std::map<std::string, double> parameters_from_material(const std::string& path) {
  sim::SimulationConfig config;
  sim::apply_material_file(path, config);
  return {{"mu", config.material.friction},
          {"mu-rol", config.material.rolling_friction},
          {"damping", config.material.local_damping}};
}

}  // namespace rheo::app
