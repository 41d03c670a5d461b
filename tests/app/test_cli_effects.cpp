// `rheo dryrun --effect` end to end through the built binary: a concealed effect recorded through
// the real drivers, the simulated SPIDER8 and Lenze and the plant model into the store, then
// `rheo diagnose --run` on the stored runs, blind. Each case's plan also runs without the effect,
// where the answer must be `none`. Where one plan cannot tell the effect from its look-alikes
// (one bed height), the right answer is `unidentifiable` naming it. The runs use --speedup 25:
// faster, a loaded machine reads the amplifier late (README, "Concealed effects in a dry run").
// More cases (a σ series, two bed heights, a rising curve) are in test_cli_effects_long.cpp.
#include <catch2/catch.hpp>

#include "dry_run_effects.hpp"

using namespace rheo::test;
using namespace rheo::test::effects;

TEST_CASE("rheo dryrun --list-effects lists every effect with its parameters, and bad specs are refused",
          "[cli][dryrun][effects]") {
  const auto list = run_command(rheo_binary() + " dryrun --list-effects");
  REQUIRE(list.exit_status == 0);
  for (const char* id :
       {"motor_slip (C11)", "seal_friction (C12)", "load_cell_drift (C15)", "centrifugal_vibration (C16)",
        "frictional_heating (C18)", "moisture_loss (C17)", "shear_localisation (B9)", "wall_slip (C13)",
        "capillary_cohesion (A1)", "rate_dependent_friction (A3)", "grain_softening (A5)"})
    CHECK(list.out.find(id) != std::string::npos);
  CHECK(list.out.find("band_width_mm") != std::string::npos);
  const auto plan = plan_at(3);
  const auto unknown = run_command(rheo_binary() + " dryrun --plan " + plan.string() + " --effect humidity_jump");
  CHECK(unknown.exit_status == 1);
  CHECK(unknown.err.find("--effect: unknown effect id 'humidity_jump'") != std::string::npos);
  const auto range =
      run_command(rheo_binary() + " dryrun --plan " + plan.string() + " --effect shear_localisation:band_width_mm=9");
  CHECK(range.exit_status == 1);
  CHECK(range.err.find("shear_localisation: band_width_mm = 9 is outside its physical range 0.5 to 6 mm") !=
        std::string::npos);
  const auto name =
      run_command(rheo_binary() + " dryrun --plan " + plan.string() + " --effect seal_friction:load=0.01");
  CHECK(name.exit_status == 1);
  CHECK(name.err.find("seal_friction: unknown parameter 'load'") != std::string::npos);
}

TEST_CASE("a shear band concealed in a dry run is named from the store, with its width", "[cli][dryrun][effects]") {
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

TEST_CASE("frictional heating concealed in an up-down sweep is named, and the same sweep without it gives none",
          "[cli][dryrun][effects]") {
  // The plant's thermal ODE warms the bed with the shear power and τ/σ falls with T; the down leg
  // meets a warmer bed than the up leg did at the same speed.
  const auto plan = plan_at(3, "up-down");
  const auto with =
      dry_run_and_diagnose("heating", flat_curve, {{plan, "--effect frictional_heating:dratio_dT_per_K=0.004"}});
  INFO(with.dump(1).substr(0, 3000));
  CHECK(with["verdict"] == "effect");
  CHECK(names(with, "frictional_heating"));
  const auto without = dry_run_and_diagnose("heating-null", flat_curve, {{plan, ""}});
  CHECK(without["verdict"] == "none");
}
