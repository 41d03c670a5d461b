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
