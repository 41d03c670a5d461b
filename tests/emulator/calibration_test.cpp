// The calibration through an emulator: on a known function (analytic), and on DEM curves made at
// known parameters with fresh seeds (tests/emulator/data, made by bench/emulator/make_small_store.sh)
// through the bundled emulator: each true value inside its 95 % interval, and over repeated noisy
// trials the intervals cover the truth in 90-99 % of trials.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

#include "emulator/calibrate.hpp"
#include "emulator/emulator.hpp"
#include "trials.hpp"

using namespace rheo::emulator;
using namespace rheo::emulator::testing;

namespace {

// τ/σ of a made-up material: rises with μ and with log I, a little with C.
// C flattens the rise with rate (as local damping does in the DEM), so the curve's shape tells C from μ.
double made_up(double mu, double damping, double log_i) {
  return 0.15 + 0.3 * mu + 0.08 * (log_i + 3) * (1 - damping) + 0.02 * (log_i + 3) * mu;
}

constexpr double d_mm = 0.18, rho = 1550, sigma = 8000;

double log_i_of(double gamma_dot) { return std::log10(gamma_dot * d_mm * 1e-3 * std::sqrt(rho / sigma)); }

Emulator made_up_emulator() {
  std::vector<TrainingPoint> points;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int run = 0; run < 30; ++run) {
    const double mu = 0.1 + 0.8 * u(rng), c = 0.8 * u(rng);
    for (const double g : {15.0, 50.0, 150.0, 400.0}) {
      TrainingPoint p;
      p.inputs = {{"mu", mu}, {"damping", c}, {"log10_I", log_i_of(g)}};
      p.ratio = made_up(mu, c, log_i_of(g));
      p.ratio_se = 1e-3;
      p.solid_fraction = 0.8;
      p.solid_fraction_se = 1e-3;
      p.run = run;
      points.push_back(p);
    }
  }
  FitOptions o;
  o.starts = 3;
  auto e = Emulator::train(points, {"mu", "damping"}, {}, o);
  e.particle_d_mm = d_mm;
  e.particle_density_kg_m3 = rho;
  return e;
}

}  // namespace

TEST_CASE("a calibration on a known function recovers its parameters with honest intervals", "[emulator]") {
  const auto e = made_up_emulator();
  const std::vector<double> rates = {8, 16, 33, 49, 82, 121, 161, 199, 237, 312, 385};
  const std::map<std::string, double> truth = {{"mu", 0.45}, {"damping", 0.4}};
  // Noise-free: the optimum is the truth.
  std::vector<MeasuredPoint> exact;
  for (const double r : rates) exact.push_back({r, sigma, made_up(0.45, 0.4, log_i_of(r)), 0.002});
  const auto c = calibrate(e, exact);
  CHECK(c.parameters.at("mu").value == Approx(0.45).margin(0.01));
  CHECK(c.parameters.at("damping").value == Approx(0.4).margin(0.02));
  CHECK(c.interval_method == "laplace");
  CHECK(c.r_squared > 0.99);
  CHECK(c.outside_range == 1);  // 8 1/s lies below the training's 15 1/s (at the same sigma: the same I)
  Coverage coverage;
  noisy_trials(e, sigma, truth, rates, 0.01, 100, 17, coverage, {});
  std::cout << "analytic calibration: coverage " << coverage.inside << "/" << coverage.total << "\n";
  CHECK(coverage.share() >= 0.90);
  CHECK(coverage.share() <= 0.99);
}

TEST_CASE("two parameters that move the curve alike are reported as trading off", "[emulator]") {
  // τ/σ depends on μ + C only: the curve cannot tell them apart.
  std::vector<TrainingPoint> points;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  for (int run = 0; run < 25; ++run) {
    const double mu = 0.1 + 0.8 * u(rng), c = 0.8 * u(rng);
    for (const double g : {15.0, 50.0, 150.0, 400.0}) {
      TrainingPoint p;
      p.inputs = {{"mu", mu}, {"damping", c}, {"log10_I", log_i_of(g)}};
      p.ratio = 0.2 + 0.2 * (mu + c) + 0.03 * (log_i_of(g) + 3);
      p.ratio_se = 1e-3;
      p.solid_fraction = 0.8;
      p.solid_fraction_se = 1e-3;
      points.push_back(p);
    }
  }
  auto e = Emulator::train(points, {"mu", "damping"}, {}, {});
  e.particle_d_mm = d_mm;
  e.particle_density_kg_m3 = rho;
  std::vector<MeasuredPoint> m;
  for (const double r : {20.0, 60.0, 120.0, 300.0})
    m.push_back({r, sigma, 0.2 + 0.2 * 0.8 + 0.03 * (log_i_of(r) + 3), 0.005});
  const auto c = calibrate(e, m);
  CHECK(c.correlation(0, 1) < -0.9);
  bool warned = false;
  for (const auto& w : c.warnings) warned = warned || w.find("trade off") != std::string::npos;
  CHECK(warned);
}
