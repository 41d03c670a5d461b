// `rheo dryrun --effect` end to end through the built binary: a concealed effect recorded through
// the real drivers, the simulated SPIDER8 and Lenze and the plant model into the store, then
// `rheo diagnose --run` on the stored runs, blind. Each case's plan also runs without the effect,
// where the answer must be `none`. Where one plan cannot tell the effect from its look-alikes
// (one bed height), the right answer is `unidentifiable` naming it. The runs use --speedup 25:
// faster, a loaded machine reads the amplifier late (README, "Concealed effects in a dry run").
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "run_command.hpp"

using namespace rheo::test;

namespace {

const std::filesystem::path out_dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-effects";
const std::string flat_curve = std::string(RHEO_SOURCE_DIR) + "/examples/dem-opalinski-2016-14pct.json";

// A plan of six speeds, two fills, a tare at every speed, at bed height δ.
std::filesystem::path plan_at(double height_mm) {
  std::filesystem::create_directories(out_dir);
  const auto plan = out_dir / ("plan-" + std::to_string(static_cast<int>(height_mm)) + "mm-" + std::to_string(::getpid()) + ".toml");
  std::ofstream(plan) << "[plan]\nmaterial = \"semolina\"\nmoisture_pct = 14.0\n[bed]\nheight_mm = " << height_mm
                      << "\n[speeds]\nrpm = [5, 20, 50, 100, 200, 300]\nmin_dwell_s = 15\nrecord_s = 15\n"
                         "[tare]\nmode = \"prompt\"\nrecord_s = 10\n[repetitions]\ncount = 2\n";
  return plan;
}

// A curve that rises with the rate (τ/σ = 0.25 + 0.15 γ̇/(γ̇ + 50), stated here, not simulated),
// against which effects that move the rate axis or cap τ/σ have something to show; the bundled
// DEM curve is flat.
std::string rising_curve() {
  const auto path = out_dir / ("rising-curve-" + std::to_string(::getpid()) + ".json");
  nlohmann::json points = nlohmann::json::array();
  for (double g : {2.0, 4.0, 8.0, 15.0, 30.0, 60.0, 120.0, 250.0, 500.0, 1000.0})
    points.push_back({{"gamma_dot_per_s", g}, {"ratio", 0.25 + 0.15 * g / (g + 50)}});
  std::filesystem::create_directories(out_dir);
  std::ofstream(path) << nlohmann::json{{"sigma_Pa", 8000}, {"points", points}}.dump();
  return path.string();
}

struct Run {
  std::filesystem::path plan;
  std::string args;  // --effect ..., --added-load-N ...
};

// Dry runs of `runs` into a fresh store, then the diagnosis of all of them together.
nlohmann::json dry_run_and_diagnose(const std::string& name, const std::string& curve, const std::vector<Run>& runs) {
  const auto db = out_dir / (name + "-" + std::to_string(::getpid()) + ".sqlite");
  std::filesystem::remove(db);
  std::string ids;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto dry = run_command(rheo_binary() + " dryrun --plan " + runs[k].plan.string() + " --db " + db.string() +
                                 " --simulated " + curve + " --speedup 25 --report " + (out_dir / (name + "-report")).string() +
                                 " " + runs[k].args);
    INFO(name << " dry run " << k + 1 << ": " << dry.err);
    REQUIRE(dry.exit_status == 0);
    ids += " --run " + std::to_string(k + 1);
  }
  const auto r = run_command(rheo_binary() + " diagnose --db " + db.string() + ids + " --simulated " + curve + " --json - -q");
  INFO(name << " diagnosis: " << r.err);
  REQUIRE(r.exit_status == 0);
  return nlohmann::json::parse(r.out);
}

bool names(const nlohmann::json& j, const std::string& id) {
  const auto& e = j["effects"];
  return std::find(e.begin(), e.end(), id) != e.end();
}

}  // namespace

TEST_CASE("rheo dryrun --list-effects lists every effect with its parameters, and bad specs are refused",
          "[cli][dryrun][effects]") {
  const auto list = run_command(rheo_binary() + " dryrun --list-effects");
  REQUIRE(list.exit_status == 0);
  for (const char* id : {"motor_slip (C11)", "seal_friction (C12)", "load_cell_drift (C15)", "centrifugal_vibration (C16)",
                         "frictional_heating (C18)", "moisture_loss (C17)", "shear_localisation (B9)", "wall_slip (C13)",
                         "capillary_cohesion (A1)", "rate_dependent_friction (A3)", "grain_softening (A5)"})
    CHECK(list.out.find(id) != std::string::npos);
  CHECK(list.out.find("band_width_mm") != std::string::npos);
  const auto plan = plan_at(3);
  const auto unknown = run_command(rheo_binary() + " dryrun --plan " + plan.string() + " --effect humidity_jump");
  CHECK(unknown.exit_status == 1);
  CHECK(unknown.err.find("--effect: unknown effect id 'humidity_jump'") != std::string::npos);
  const auto range = run_command(rheo_binary() + " dryrun --plan " + plan.string() + " --effect shear_localisation:band_width_mm=9");
  CHECK(range.exit_status == 1);
  CHECK(range.err.find("shear_localisation: band_width_mm = 9 is outside its physical range 0.5 to 6 mm") != std::string::npos);
  const auto name = run_command(rheo_binary() + " dryrun --plan " + plan.string() + " --effect seal_friction:load=0.01");
  CHECK(name.exit_status == 1);
  CHECK(name.err.find("seal_friction: unknown parameter 'load'") != std::string::npos);
}

TEST_CASE("a shear band concealed in a dry run is named from the store; the same plan without it gives none",
          "[cli][dryrun][effects]") {
  const auto plan = plan_at(3);
  const auto with = dry_run_and_diagnose("band", flat_curve, {{plan, "--effect shear_localisation:band_width_mm=1.5"}});
  INFO(with.dump(1).substr(0, 3000));
  CHECK(with["verdict"] == "effect");
  CHECK(names(with, "shear_localisation"));
  REQUIRE(with["parameters"].contains("band_width_mm"));
  CHECK(with["parameters"]["band_width_mm"]["value"].get<double>() == Approx(1.5).epsilon(0.25));
}

TEST_CASE("the plan of the effect cases, run without an effect, is diagnosed none", "[cli][dryrun][effects]") {
  const auto j = dry_run_and_diagnose("null", flat_curve, {{plan_at(3), ""}});
  INFO(j.dump(1).substr(0, 3000));
  CHECK(j["verdict"] == "none");
  CHECK(j["effects"].empty());
  CHECK(j["fit_before"]["rmse"].get<double>() < 0.01);
}

TEST_CASE("n² vibration concealed at one bed height is unidentifiable, naming centrifugal_vibration first",
          "[cli][dryrun][effects]") {
  // At one δ an n² weakening and a friction falling with γ̇ (∝ n here) look alike (catalogue 0b).
  const auto j = dry_run_and_diagnose("vibration", flat_curve, {{plan_at(3), "--effect centrifugal_vibration"}});
  INFO(j.dump(1).substr(0, 3000));
  CHECK(j["verdict"] == "unidentifiable");
  REQUIRE(!j["effects"].empty());
  CHECK(j["effects"][0] == "centrifugal_vibration");
}

TEST_CASE("wall slip concealed under a rising curve is unidentifiable naming wall_slip; without it, none",
          "[cli][dryrun][effects]") {
  const auto curve = rising_curve();
  const auto plan = plan_at(3);
  const auto with = dry_run_and_diagnose("wall", curve, {{plan, "--effect wall_slip:wall_friction=0.3"}});
  INFO(with.dump(1).substr(0, 3000));
  CHECK(with["verdict"] == "unidentifiable");
  CHECK(names(with, "wall_slip"));
  CHECK(with["fit_after"]["rmse"].get<double>() < with["fit_before"]["rmse"].get<double>());
  const auto without = dry_run_and_diagnose("wall-null", curve, {{plan, ""}});
  CHECK(without["verdict"] == "none");
}

TEST_CASE("a loaded seal concealed in dry runs at two bed heights is named seal_friction",
          "[cli][dryrun][effects]") {
  const auto j = dry_run_and_diagnose("seal", flat_curve,
                                      {{plan_at(3), "--effect seal_friction"}, {plan_at(5), "--effect seal_friction"}});
  INFO(j.dump(1).substr(0, 3000));
  CHECK(j["verdict"] == "effect");
  CHECK(names(j, "seal_friction"));
  CHECK(j["fit_after"]["rmse"].get<double>() < j["fit_before"]["rmse"].get<double>());
}

TEST_CASE("capillary cohesion concealed in a σ series of dry runs is named, its interval holding the bridges' 187 Pa",
          "[cli][dryrun][effects]") {
  // Three runs with 0, 12 and 30 N on the plate (σ ≈ 7.6, 13.3, 22 kPa). The plant makes the cohesion
  // from Willett bridges summed by Rumpf (624 Pa with every contact wet at 14 %, tests/plant), here
  // on 30 % of the contacts: 187 Pa; the diagnosis fits a cohesion over σ, a form of its own.
  const auto plan = plan_at(3);
  const std::string effect = "--effect capillary_cohesion:wet_contact_share=0.3";
  const auto j = dry_run_and_diagnose("cohesion", flat_curve,
                                      {{plan, effect}, {plan, effect + " --added-load-N 12"}, {plan, effect + " --added-load-N 30"}});
  INFO(j.dump(1).substr(0, 3000));
  CHECK(j["verdict"] == "effect");
  CHECK(names(j, "capillary_cohesion"));
  REQUIRE(j["parameters"].contains("cohesion_Pa"));
  CHECK(j["parameters"]["cohesion_Pa"]["ci95_low"].get<double>() < 187);
  CHECK(j["parameters"]["cohesion_Pa"]["ci95_high"].get<double>() > 187);
}
