// `rheo diagnose` and `rheo prove` end to end through the built binary, on cases made by the
// blind generator (prove/): the JSON's fields, the report folder, the store, the suggested plan
// that `rheo plan check` accepts, clear errors, and a 10-case proof.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "run_command.hpp"

using namespace rheo::test;

namespace {

const std::filesystem::path out_dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-diagnose";
const std::string curve = std::string(RHEO_SOURCE_DIR) + "/examples/dem-opalinski-2016-14pct.json";

// Eight generated cases (seed 1): case 1 is a null, case 4 a shear band at two bed heights, case 5
// a frictional step at one bed height (which a seal's load part can also make).
const std::filesystem::path& cases() {
  static const auto dir = [] {
    // One folder per process: ctest runs each test case as its own process, in parallel.
    const auto d = out_dir / ("cases-" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    const auto r = run_command(rheo_binary() + " prove make --cases 8 --seed 1 --out " + d.string());
    REQUIRE(r.exit_status == 0);
    return d;
  }();
  return dir;
}

std::string logs_of(int k) {
  std::string s;
  for (const auto& e : std::filesystem::directory_iterator(cases() / ("case-00" + std::to_string(k))))
    if (e.path().extension() == ".csv") s += " " + e.path().string();
  return s;
}

}  // namespace

TEST_CASE("rheo diagnose writes the JSON the issue names, a report with the figure, and stores the diagnosis",
          "[cli][diagnose]") {
  const auto report = out_dir / "report";
  const auto db = out_dir / "diagnose.sqlite";
  std::filesystem::remove_all(report);
  std::filesystem::remove(db);
  const auto r = run_command(rheo_binary() + " diagnose" + logs_of(4) + " --simulated " + curve +
                             " --json - --report " + report.string() + " --db " + db.string());
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["verdict"] == "effect");
  REQUIRE(j["effects"].size() >= 1);
  CHECK(j["effects"][0] == "shear_localisation");
  CHECK(j["mismatch"].contains("axis"));
  for (const char* key : {"rmse", "r_squared", "chi2_red", "bic", "heldout_rmse"}) {
    CHECK(j["fit_before"].contains(key));
    CHECK(j["fit_after"].contains(key));
  }
  CHECK(j["fit_after"]["rmse"].get<double>() < j["fit_before"]["rmse"].get<double>());
  REQUIRE(j["parameters"].contains("band_width_mm"));
  const auto& w = j["parameters"]["band_width_mm"];
  CHECK(w["ci95_low"].get<double>() <= w["value"].get<double>());
  CHECK(w["value"].get<double>() <= w["ci95_high"].get<double>());
  CHECK(w["unit"] == "mm");
  CHECK(j["candidates"].size() == 17);
  CHECK(j["baseline"].contains("calibration"));
  CHECK(!j["text"].get<std::string>().empty());
  CHECK(std::filesystem::exists(report / "diagnosis.json"));
  CHECK(std::filesystem::exists(report / "visits.csv"));
  CHECK(std::filesystem::file_size(report / "diagnosis.png") > 1000);
  CHECK(std::filesystem::exists(report / "diagnosis.svg"));
  CHECK(r.err.find("stored diagnosis 1") != std::string::npos);
}

TEST_CASE("rheo diagnose answers none on a null case", "[cli][diagnose]") {
  const auto r = run_command(rheo_binary() + " diagnose" + logs_of(1) + " --simulated " + curve + " --json - -q");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["verdict"] == "none");
  CHECK(j["effects"].empty());
}

TEST_CASE("an unidentifiable verdict writes the separating measurement as a plan rheo plan check accepts",
          "[cli][diagnose]") {
  const auto plan = out_dir / "separating-plan.toml";
  std::filesystem::remove(plan);
  const auto r = run_command(rheo_binary() + " diagnose" + logs_of(5) + " --simulated " + curve +
                             " --json - -q --suggest-plan " + plan.string());
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["verdict"] == "unidentifiable");
  CHECK(!j["separating_measurement"].get<std::string>().empty());
  REQUIRE(std::filesystem::exists(plan));
  const auto check = run_command(rheo_binary() + " plan check " + plan.string());
  INFO(check.out << check.err);
  CHECK(check.exit_status == 0);
}

TEST_CASE("rheo diagnose refuses bad input with a clear error naming the file", "[cli][diagnose]") {
  const auto none = run_command(rheo_binary() + " diagnose" + logs_of(1));
  CHECK(none.exit_status == 1);
  CHECK(none.err.find("--simulated") != std::string::npos);
  // A curve that stops at 50 1/s cannot predict the recorded 5-300 rpm: never extrapolated.
  const auto short_curve = out_dir / "short-curve.json";
  std::ofstream(short_curve) << R"({"sigma_Pa": 8000, "points": [{"gamma_dot_per_s": 1, "ratio": 0.27},
                                  {"gamma_dot_per_s": 50, "ratio": 0.28}]})";
  const auto r = run_command(rheo_binary() + " diagnose" + logs_of(1) + " --simulated " + short_curve.string());
  CHECK(r.exit_status == 1);
  CHECK(r.err.find(".csv: the visit at") != std::string::npos);
  CHECK(r.err.find("above its highest rate") != std::string::npos);
  const auto not_json = out_dir / "not-a-curve.json";
  std::ofstream(not_json) << "points: none";
  const auto q = run_command(rheo_binary() + " diagnose" + logs_of(1) + " --simulated " + not_json.string());
  CHECK(q.exit_status == 1);
  CHECK(q.err.find("not-a-curve.json") != std::string::npos);
}

TEST_CASE("a 10-case blind proof meets the issue's thresholds: 90 % right, every null case none, none misnamed",
          "[cli][prove][proof]") {
  // The issue's aim on a proof of 10 cases (seed 1, two nulls): at least 9 right, both nulls
  // answered none, no effect case misnamed. On 22 Dec 2026 it gave 9 of 10; the one miss was rate
  // friction on a design blind to it, answered unidentifiable without naming it. It gave 5 of 10
  // with one misnamed on 16 Dec 2026.
  const auto r = run_command(rheo_binary() + " prove --cases 10 --seed 1 --json -");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  REQUIRE(j["null_cases"].get<int>() >= 2);
  CHECK(j["null_none_rate"].get<double>() >= 0.95);
  int misnamed = 0;
  for (const auto& c : j["cases"])
    if (c["verdict"] == "effect" && c["effects"][0] != c["effect"]) ++misnamed;
  CHECK(misnamed == 0);
  CHECK(j["accuracy"].get<double>() >= 0.9);
}

TEST_CASE("a dry run whose bed follows the simulated curve is stored, and its diagnosis from the store is none",
          "[cli][diagnose][dryrun]") {
  // The whole chain: the real run engine and drivers against the simulated SPIDER8 and Lenze, a bed
  // that follows the DEM curve (rheo dryrun --simulated), the store, then rheo diagnose --run.
  const auto db = out_dir / "dryrun.sqlite";
  const auto plan = out_dir / "short-plan.toml";
  std::filesystem::create_directories(out_dir);  // ctest runs this case alone, before any other made it
  std::filesystem::remove(db);
  std::ofstream(plan) << "[plan]\nmaterial = \"semolina\"\nmoisture_pct = 14.0\n[bed]\nheight_mm = 3.0\n"
                         "[speeds]\nrpm = [5, 20, 50, 100, 200, 300]\nmin_dwell_s = 15\nrecord_s = 20\n"
                         "[tare]\nmode = \"prompt\"\nrecord_s = 15\n[repetitions]\ncount = 2\n";
  const auto dry = run_command(rheo_binary() + " dryrun --plan " + plan.string() + " --db " + db.string() +
                               " --simulated " + curve + " --speedup 100 --report " + (out_dir / "dryrun").string());
  INFO(dry.err);
  REQUIRE(dry.exit_status == 0);
  const auto r =
      run_command(rheo_binary() + " diagnose --db " + db.string() + " --run 1 --simulated " + curve + " --json - -q");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["verdict"] == "none");
  CHECK(j["fit_before"]["rmse"].get<double>() < 0.01);
}
