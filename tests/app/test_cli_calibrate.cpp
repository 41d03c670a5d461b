// `rheo calibrate`, `rheo emulator check|suggest` and `rheo diagnose --emulator` as a user runs
// them, on the bundled emulator and example log.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "run_command.hpp"
#include "sweep_fixture.hpp"

using namespace rheo::test;
using Catch::Matchers::Contains;

namespace {
// An SD as `rheo emulator check` prints it.
std::string fmt_sd(double sd) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", sd);
  return text;
}
std::string bundled() { return source_path("examples/emulator/opalinski-2016.json"); }
}  // namespace

TEST_CASE("rheo calibrate of the bundled log writes parameters with intervals, correlation, R2 and RMSE") {
  const auto r = run_command(rheo_binary() + " calibrate " + source_path("examples/semolina-14pct.csv") +
                             " --emulator " + bundled() + " --json - -q");
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* name : {"mu", "mu-rol", "damping"}) {
    const auto& p = j["parameters"][name];
    CHECK(p["ci95_low"].get<double>() <= p["value"].get<double>());
    CHECK(p["value"].get<double>() <= p["ci95_high"].get<double>());
    CHECK(j["correlation"][name][name].get<double>() == Approx(1.0));
  }
  // The synthetic semolina (τ/σ 0.59-0.75) lies above every emulated curve: μ at the top of its
  // range, said in a warning; all 12 points inside the emulator's I range (3.5-570 1/s at 8 kPa).
  CHECK(j["parameters"]["mu"]["value"].get<double>() > 0.85);
  CHECK(j["points_used"] == 12);
  CHECK(j["points_outside_range"] == 0);
  CHECK(j["r_squared"].get<double>() < 0);
  CHECK(j["rmse"].get<double>() > 0.2);
  CHECK_THAT(j["warnings"].dump(), Contains("edge of the emulator"));
}

TEST_CASE("rheo emulator suggest writes a points design and rheo emulator check the errors") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-emulator";
  std::filesystem::create_directories(dir);
  const auto toml = (dir / "more.toml").string();
  const auto r = run_command(rheo_binary() + " emulator suggest " + bundled() + " --runs 3 --out " + toml);
  REQUIRE(r.exit_status == 0);
  const auto text = slurp(toml);
  CHECK_THAT(text, Contains("design = \"points\""));
  std::size_t points = 0;
  for (auto at = text.find("[[point]]"); at != std::string::npos; at = text.find("[[point]]", at + 1)) ++points;
  CHECK(points == 3);
  const auto c = run_command(rheo_binary() + " emulator check " + bundled());
  REQUIRE(c.exit_status == 0);
  CHECK_THAT(c.out, Contains("LOO"));
  // The pooled seed-to-seed SD of τ/σ, from the check runs' seeds 2 and 3 (45 dof), by hand:
  const auto sd =
      run_command("sqlite3 " + source_path("examples/emulator/stores/opalinski-2016-check.sqlite") +
                  " \"SELECT json_extract(parameters_json, '$.sweep.point'), json_extract(parameters_json, "
                  "'$.cell.normal-stress-Pa'), json_extract(p.value, '$.gamma_dot_per_s'), "
                  "json_extract(p.value, '$.ratio') FROM simulations, json_each(result_json, '$.points') p\"");
  std::map<std::string, std::vector<double>> groups;
  std::istringstream rows(sd.out);
  for (std::string row; std::getline(rows, row);) {
    const auto bar = row.rfind('|');
    groups[row.substr(0, bar)].push_back(std::stod(row.substr(bar + 1)));
  }
  double ss = 0;
  std::size_t dof = 0;
  for (const auto& [key, ratios] : groups) {
    double mean = 0;
    for (double x : ratios) mean += x / static_cast<double>(ratios.size());
    for (double x : ratios) ss += (x - mean) * (x - mean);
    dof += ratios.size() - 1;
  }
  CHECK(dof == 45);
  CHECK_THAT(c.out, Contains(fmt_sd(std::sqrt(ss / static_cast<double>(dof)))));
}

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

TEST_CASE("rheo diagnose --emulator takes its baseline from the emulator at the calibrated parameters") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-emulator-diagnose";
  std::filesystem::create_directories(dir);
  const auto cal = (dir / "cal.json").string();
  const auto log = source_path("examples/semolina-14pct.csv");
  REQUIRE(
      run_command(rheo_binary() + " calibrate " + log + " --emulator " + bundled() + " -q --json " + cal).exit_status ==
      0);
  const auto r = run_command(rheo_binary() + " diagnose " + log + " --emulator " + bundled() + " --calibration " + cal +
                             " --json -");
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.err, Contains("the baseline from the emulator"));
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["inputs"]["emulator"] == bundled());
  // The material file's C = 0 lies outside the bundled emulator's box: said, not extrapolated.
  const auto m = run_command(rheo_binary() + " diagnose " + log + " --emulator " + bundled() + " --material " +
                             source_path("sim/materials/opalinski-2016-table2.toml"));
  CHECK(m.exit_status != 0);
  CHECK_THAT(m.err, Contains("damping = 0 lies outside the emulator's range"));
}

TEST_CASE("rheo calibrate names the file that is not an emulator") {
  const auto r = run_command(rheo_binary() + " calibrate " + source_path("examples/semolina-14pct.csv") +
                             " --emulator " + source_path("examples/dem-opalinski-2016-14pct.json"));
  CHECK(r.exit_status != 0);
  CHECK_THAT(r.err, Contains("dem-opalinski-2016-14pct.json: not an emulator"));
}
