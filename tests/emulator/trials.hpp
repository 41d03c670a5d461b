#pragma once
// Repeated noisy calibrations at a known truth, for the coverage of the 95 % intervals.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <random>

#include "emulator/calibrate.hpp"

namespace rheo::emulator::testing {

struct Coverage {
  int inside = 0, total = 0;
  double share() const { return total ? static_cast<double>(inside) / total : 0; }
};

// Curves at `truth` with Gaussian noise of SD `noise` (+ the emulator's own uncertainty drawn per
// point, as the likelihood assumes), calibrated `trials` times.
// One curve at each normal stress of `sigmas` per trial (a σ series), the same rates at each.
inline void noisy_trials(const Emulator& e, const std::vector<double>& sigmas,
                         const std::map<std::string, double>& truth, const std::vector<double>& rates, double noise,
                         int trials, std::uint64_t seed, Coverage& coverage, const CalibrationOptions& options) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> x(e.inputs().size());
  for (std::size_t k = 0; k < x.size(); ++k)
    if (truth.count(e.inputs()[k].name)) x[k] = truth.at(e.inputs()[k].name);
  const auto li = *e.input_index("log10_I");
  for (int t = 0; t < trials; ++t) {
    std::vector<MeasuredPoint> m;
    for (const double sigma : sigmas)
      for (const double r : rates) {
        x[li] = std::log10(r * e.particle_d_mm * 1e-3 * std::sqrt(e.particle_density_kg_m3 / sigma));
        const auto p = e.predict_ratio(x.data());
        m.push_back({r, sigma, p.mean + p.sd * g(rng) + noise * g(rng), noise});
      }
    const auto c = calibrate(e, m, options);
    for (const auto& [name, value] : truth) {
      const auto& p = c.parameters.at(name);
      ++coverage.total;
      if (value >= p.ci95_low && value <= p.ci95_high) ++coverage.inside;
    }
  }
}

inline void noisy_trials(const Emulator& e, double sigma, const std::map<std::string, double>& truth,
                         const std::vector<double>& rates, double noise, int trials, std::uint64_t seed,
                         Coverage& coverage, const CalibrationOptions& options) {
  noisy_trials(e, std::vector<double>{sigma}, truth, rates, noise, trials, seed, coverage, options);
}

inline nlohmann::json read(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  nlohmann::json j;
  in >> j;
  return j;
}

}  // namespace rheo::emulator::testing
