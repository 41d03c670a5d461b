// DEM curves made at three known parameter sets inside the design, off its points, on fresh seeds
// 2 and 3, each at 4, 8 and 16 kPa (tests/emulator/data/truth-curves.json: the held-out check runs
// of examples/emulator/opalinski-2016-check.toml, taken out by bench/emulator/truth_curves.py),
// calibrated through the bundled emulator; then repeated noisy trials at the same truths over the
// rig's speeds, for the coverage of the 95 % intervals (printed; the README reports it).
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
  REQUIRE(truths.size() == 6);  // three parameter sets, two seeds
  Coverage coverage, lab, series;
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
    // noise of the DEM's own size (its mean SE and the nugget), and again with 0.01 in τ/σ, a
    // measured curve four times steadier than one DEM seed of this strip; then with the DEM's
    // noise on a σ series at 4, 8 and 16 kPa, the design the truth curves themselves have.
    rates = {16, 33, 49, 82, 121, 161, 199, 237, 312, 385};
    double noise = 0;
    for (const auto& p : m) noise += p.ratio_se / static_cast<double>(m.size());
    CalibrationOptions o;
    o.starts = 3;
    o.mcmc_steps = 4000;
    noisy_trials(e, 8000, truth, rates, noise, 20, 100 + static_cast<std::uint64_t>(set), coverage, o);
    noisy_trials(e, 8000, truth, rates, 0.01, 20, 200 + static_cast<std::uint64_t>(set), lab, o);
    noisy_trials(e, {4000, 8000, 16000}, truth, rates, noise, 20, 300 + static_cast<std::uint64_t>(set++), series, o);
  }
  std::cout << "DEM truths inside their 95 % intervals: " << truths_inside << "/" << truths_total << "\n";
  // 18 true values against 95 % intervals: 17.1 expected inside, and 16 or more with probability
  // 0.94 when the intervals mean what they say. Measured 17 of 18 (README); fewer than 16 would
  // say the intervals are too narrow.
  CHECK(truths_inside >= truths_total - 2);
  std::cout << "DEM-truth calibration: coverage " << coverage.inside << "/" << coverage.total << " = "
            << coverage.share() << "\n";
  // Measured 360/360 (README), above the 90-99 % aimed at: one curve whose points scatter by the
  // DEM's seed-to-seed SD (0.042 in τ/σ on this 300-grain strip) hardly constrains μ, μ_rol and C,
  // so the chain's intervals fill most of the design's range and a flat prior bounded by it covers
  // a central truth. Intervals too narrow are the failure that misleads: the lower end is asserted.
  CHECK(coverage.share() >= 0.90);
  std::cout << "noise 0.01: coverage " << lab.inside << "/" << lab.total << " = " << lab.share() << "\n";
  CHECK(lab.share() >= 0.90);  // measured 356/360 = 98.9 %
  std::cout << "sigma series 4, 8, 16 kPa: coverage " << series.inside << "/" << series.total << " = " << series.share()
            << "\n";
  // Measured 355/360 = 98.6 % (22 Dec 2026): three curves constrain what one could not, and the
  // intervals come off the prior's bounds. The aim is 90-99 %, and both ends are asserted here.
  CHECK(series.share() >= 0.90);
  CHECK(series.share() <= 0.99);
}
