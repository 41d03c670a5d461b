// Emulator predictions per second on one thread: mean only, and mean with its SD (a triangular
// solve per point), at random inputs over the emulator's box. Load and machine go beside the
// figure (bench/emulator/README.md).
//   build/bench/emulator_prediction_speed examples/emulator/opalinski-2016.json [--predictions N]
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <ctime>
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
  // Wall and CPU time (the machine is shared: the CPU time is what one core spends).
  auto t0 = clock::now();
  std::clock_t c0 = std::clock();
  for (int i = 0; i < n; ++i) sink += e.predict_ratio_mean(&x[i * d]);
  const double mean_s = std::chrono::duration<double>(clock::now() - t0).count();
  const double mean_cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const int m = std::max(1, n / 10);
  t0 = clock::now();
  c0 = std::clock();
  for (int i = 0; i < m; ++i) sink += e.predict_ratio(&x[i * d]).sd;
  const double sd_s = std::chrono::duration<double>(clock::now() - t0).count();
  const double sd_cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  std::cout << fmt::format("{} training points, {} inputs\n", e.ratio_process().size(), d);
  std::cout << fmt::format("mean only: {} predictions in {:.3f} s wall = {:.0f}/s; {:.3f} s CPU = {:.0f}/s per core\n",
                           n, mean_s, n / mean_s, mean_cpu, n / mean_cpu);
  std::cout << fmt::format("mean + SD: {} predictions in {:.3f} s wall = {:.0f}/s; {:.3f} s CPU = {:.0f}/s per core\n",
                           m, sd_s, m / sd_s, sd_cpu, m / sd_cpu);
  std::cerr << "(checksum " << sink << ")\n";
  return 0;
}
