// `rheo emulator check --db` and `rheo emulator build --seed-sd-db` on stores of tiny DEM runs made
// here: the seed-to-seed SD computed by hand from the runs' own JSON. Labelled slow: five DEM runs
// take about 15 s, and under the sanitizers over 4 minutes.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_command.hpp"
#include "sweep_fixture.hpp"

using namespace rheo::test;
using Catch::Matchers::Contains;

namespace {
std::string bundled() { return source_path("examples/emulator/opalinski-2016.json"); }
// An SD as `rheo emulator check` prints it.
std::string fmt_sd(double sd) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", sd);
  return text;
}
}  // namespace

TEST_CASE(
    "rheo emulator check takes the seed-to-seed SD of a held-out store with repeated seeds and emulator build "
    "--seed-sd-db keeps it with the build that ran the DEM") {
  // Two DEM curves at one parameter set, seeds 1 and 2, two rates: the pooled SD is
  // sqrt(sum over rates of (r1 - r2)^2 / 2, over 2 dof), computed here from their own JSON.
  const auto dir = fresh_dir("cli-emulator-seed-sd");
  const auto db = (dir / "held.sqlite").string();
  std::vector<nlohmann::json> curves;
  for (const int seed : {1, 2}) {
    const auto json = (dir / ("seed-" + std::to_string(seed) + ".json")).string();
    const auto r = run_command(
        rheo_binary() +
        " simulate --quiet --particles 160 --strip-length-mm 2 --min-layer-diameters 10 --kappa 2000 --max-strain 0.3"
        " --transient-strain 0.05 --sample-strain 0.01 --settle-time-s 0.001 --compaction-time-s 0.001"
        " --normal-stress-Pa 2000 --rates 200,50 --mu 0.4 --mu-rol 0.1 --damping 0.2 --seed " +
        std::to_string(seed) + " --db " + db + " --json " + json);
    INFO(r.err);
    REQUIRE(r.exit_status == 0);
    curves.push_back(nlohmann::json::parse(slurp(json)));
  }
  double ss = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const double d = curves[0]["points"][i]["ratio"].get<double>() - curves[1]["points"][i]["ratio"].get<double>();
    ss += d * d / 2;
  }
  const auto report = (dir / "check.json").string();
  const auto c = run_command(rheo_binary() + " emulator check " + bundled() + " --db " + db + " --json " + report);
  INFO(c.err);
  REQUIRE(c.exit_status == 0);
  CHECK_THAT(c.out, Contains("seed-to-seed SD of " + db + " (1 parameter sets with repeated seeds, 2 dof)"));
  const auto j = nlohmann::json::parse(slurp(report));
  CHECK(j["held_out_store_seed_to_seed_sd"]["ratio"].get<double>() == Approx(std::sqrt(ss / 2)).epsilon(1e-12));
  // The held-out store's parameters are the same in both runs, so they are its fixed values, not
  // the points' inputs: all four points are still predicted.
  CHECK(j["ratio"]["held_out"]["points"] == 4);

  // A training store of one seed per point (μ 0.4 and 0.6, seed 1) has no seed-to-seed SD of its
  // own: `--seed-sd-db` takes it from the held-out store, names that store, and the provenance
  // names the build that ran the DEM.
  const auto train = (dir / "train.sqlite").string();
  for (const char* mu : {"0.4", "0.6"}) {
    const auto r = run_command(
        rheo_binary() +
        " simulate --quiet --particles 160 --strip-length-mm 2 --min-layer-diameters 10 --kappa 2000 --max-strain "
        "0.3 --transient-strain 0.05 --sample-strain 0.01 --settle-time-s 0.001 --compaction-time-s 0.001"
        " --normal-stress-Pa 2000 --rates 200,50 --mu-rol 0.1 --damping 0.2 --seed 1 --mu " +
        std::string(mu) + " --db " + train);
    REQUIRE(r.exit_status == 0);
  }
  const auto built = (dir / "built.json").string();
  const auto b = run_command(rheo_binary() + " emulator build -q --starts 1 --db " + train + " --out " + built +
                             " --seed-sd-db " + db);
  INFO(b.err);
  REQUIRE(b.exit_status == 0);
  const auto e = nlohmann::json::parse(slurp(built));
  CHECK(e["provenance"]["seed_to_seed_sd"]["ratio"].get<double>() == Approx(std::sqrt(ss / 2)).epsilon(1e-12));
  CHECK(e["provenance"]["seed_to_seed_groups"] == 1);
  CHECK(e["provenance"]["seed_to_seed_db"] == db);
  const auto version = run_command(rheo_binary() + " --version");
  const auto line = version.out.substr(0, version.out.find('\n'));
  CHECK(e["provenance"]["dem_software_versions"] == nlohmann::json::array({line}));
  // `emulator check` without a store then judges the errors against that SD.
  const auto own = run_command(rheo_binary() + " emulator check " + built);
  REQUIRE(own.exit_status == 0);
  CHECK_THAT(own.out, Contains(fmt_sd(std::sqrt(ss / 2))));
  // A store without repeated seeds cannot give one.
  const auto none = run_command(rheo_binary() + " emulator build -q --starts 1 --db " + train + " --out " + built +
                                " --seed-sd-db " + train);
  CHECK(none.exit_status != 0);
  CHECK_THAT(none.err, Contains("has no parameter set run with two or more DEM seeds"));
}
