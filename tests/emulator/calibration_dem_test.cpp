// DEM curves made at three known parameter sets inside the design, on fresh seeds
// (tests/emulator/data/truth-curves.json, made by bench/emulator/make_small_store.sh), calibrated
// through the bundled emulator; then repeated noisy trials at the same truths over the rig's
// eleven speeds, for the coverage of the 95 % intervals (printed; the README reports it).
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>

#include "emulator/calibrate.hpp"
#include "emulator/emulator.hpp"
#include "trials.hpp"

using namespace rheo::emulator;
using namespace rheo::emulator::testing;

TEST_CASE("DEM curves at known parameters are recovered through the bundled emulator", "[emulator][dem]") {
  const auto e = Emulator::from_json(read(RHEO_SOURCE_DIR "/examples/emulator/opalinski-2016.json"), "bundled");
  const auto truths = read(RHEO_SOURCE_DIR "/tests/emulator/data/truth-curves.json");
  REQUIRE(truths.size() == 3);
  Coverage coverage;
  int set = 0, truths_inside = 0, truths_total = 0;
  for (const auto& t : truths) {
    std::map<std::string, double> truth = t["parameters"].get<std::map<std::string, double>>();
    std::vector<MeasuredPoint> m;
    std::vector<double> rates;
    const double nugget = e.ratio_process().nugget_sd();
    for (const auto& p : t["points"]) {
      const double se = p["ratio_se"].get<double>();
      m.push_back({p["gamma_dot_per_s"].get<double>(), p["sigma_Pa"].get<double>(), p["ratio"].get<double>(),
                   std::sqrt(se * se + nugget * nugget)});
      rates.push_back(p["gamma_dot_per_s"].get<double>());
    }
    const auto c = calibrate(e, m);
    for (const auto& [name, value] : truth) {
      const auto& p = c.parameters.at(name);
      const bool in = value >= p.ci95_low && value <= p.ci95_high;
      std::cout << t["name"].get<std::string>() << ": " << name << " = " << value << " against " << p.value << " ["
                << p.ci95_low << ", " << p.ci95_high << "] " << (in ? "inside" : "OUTSIDE") << "\n";
      ++truths_total;
      if (in) ++truths_inside;
    }
    // Repeated noisy trials at the truth over the rig's speeds inside the training range, with
    // noise of the DEM's own size (its mean SE and the nugget).
    rates = {16, 33, 49, 82, 121, 161, 199, 237, 312, 385};
    double noise = 0;
    for (const auto& p : m) noise += p.ratio_se / static_cast<double>(m.size());
    CalibrationOptions o;
    o.starts = 3;
    o.mcmc_steps = 4000;
    noisy_trials(e, 8000, truth, rates, noise, 40, 100 + static_cast<std::uint64_t>(set++), coverage, o);
  }
  std::cout << "DEM truths inside their 95 % intervals: " << truths_inside << "/" << truths_total << "\n";
  CHECK(truths_inside == truths_total);
  std::cout << "DEM-truth calibration: coverage " << coverage.inside << "/" << coverage.total << " = "
            << coverage.share() << "\n";
  // Measured 356/360 = 0.989 (README): near the upper end, because the chain's intervals fill much
  // of the design's range on so few noisy points, and a flat prior bounded by the range over-covers
  // a central truth. Intervals too narrow are the failure that misleads: the lower end is asserted.
  CHECK(coverage.share() >= 0.90);
}
