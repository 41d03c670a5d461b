// Emulator predictions per second on one thread: mean only, and mean with its SD (a triangular
// solve per point), at random inputs over the emulator's box. Load and machine go beside the
// figure (bench/emulator/README.md).
//   build/bench/emulator_prediction_speed examples/emulator/opalinski-2016.json [--predictions N]
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <random>

#include "emulator/emulator.hpp"

int main(int argc, char** argv) {
  CLI::App app{"emulator predictions per second"};
  std::string path;
  int n = 200000;
  app.add_option("EMULATOR", path)->required();
  app.add_option("--predictions", n)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::ifstream in(path);
  nlohmann::json j;
  in >> j;
  const auto e = rheo::emulator::Emulator::from_json(j, path);
  const auto d = e.inputs().size();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> x(static_cast<std::size_t>(n) * d);
  for (int i = 0; i < n; ++i)
    for (std::size_t k = 0; k < d; ++k)
      x[i * d + k] = e.inputs()[k].low + u(rng) * (e.inputs()[k].high - e.inputs()[k].low);
  using clock = std::chrono::steady_clock;
  double sink = 0;
  auto t0 = clock::now();
  for (int i = 0; i < n; ++i) sink += e.predict_ratio_mean(&x[i * d]);
  const double mean_s = std::chrono::duration<double>(clock::now() - t0).count();
  const int m = std::max(1, n / 10);
  t0 = clock::now();
  for (int i = 0; i < m; ++i) sink += e.predict_ratio(&x[i * d]).sd;
  const double sd_s = std::chrono::duration<double>(clock::now() - t0).count();
  std::cout << fmt::format("{} training points, {} inputs\n", e.ratio_process().size(), d);
  std::cout << fmt::format("mean only: {} predictions in {:.3f} s = {:.0f} per second\n", n, mean_s, n / mean_s);
  std::cout << fmt::format("mean + SD: {} predictions in {:.3f} s = {:.0f} per second\n", m, sd_s, m / sd_s);
  std::cerr << "(checksum " << sink << ")\n";
  return 0;
}
