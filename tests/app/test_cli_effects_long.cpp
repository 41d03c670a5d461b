// More dry runs with concealed effects, diagnosed from the store (see test_cli_effects.cpp): a σ
// series of three runs, an effect at one bed height that the plan cannot separate, and effects
// under a rising curve. Labelled long (about 4 minutes on a loaded machine): run them with
// ctest -L long -R concealed. The seal at two bed heights is here too.
#include <catch2/catch.hpp>

#include "dry_run_effects.hpp"

using namespace rheo::test;
using namespace rheo::test::effects;

TEST_CASE("n² vibration concealed at one bed height is unidentifiable, naming centrifugal_vibration first",
          "[cli][dryrun][effects]") {
  // At one δ an n² weakening and a friction falling with γ̇ (∝ n here) look alike (catalogue 0b).
  const auto j = dry_run_and_diagnose("vibration", flat_curve, {{plan_at(3), "--effect centrifugal_vibration"}});
  INFO(j.dump(1).substr(0, 3000));
  CHECK(j["verdict"] == "unidentifiable");
  REQUIRE(!j["effects"].empty());
  CHECK(j["effects"][0] == "centrifugal_vibration");
}

TEST_CASE("wall slip concealed under a rising curve is unidentifiable naming wall_slip, and without it none",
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

TEST_CASE("capillary cohesion concealed in a σ series of dry runs is named, its interval holding the bridges' 187 Pa",
          "[cli][dryrun][effects]") {
  // Three runs with 0, 12 and 30 N on the plate (σ ≈ 7.6, 13.3, 22 kPa). The plant makes the cohesion
  // from Willett bridges summed by Rumpf (624 Pa with every contact wet at 14 %, tests/plant), here
  // on 30 % of the contacts: 187 Pa; the diagnosis fits a cohesion over σ, a form of its own.
  const auto plan = plan_at(3);
  const std::string effect = "--effect capillary_cohesion:wet_contact_share=0.3";
  const auto j = dry_run_and_diagnose(
      "cohesion", flat_curve,
      {{plan, effect}, {plan, effect + " --added-load-N 12"}, {plan, effect + " --added-load-N 30"}});
  INFO(j.dump(1).substr(0, 3000));
  CHECK(j["verdict"] == "effect");
  CHECK(names(j, "capillary_cohesion"));
  REQUIRE(j["parameters"].contains("cohesion_Pa"));
  CHECK(j["parameters"]["cohesion_Pa"]["ci95_low"].get<double>() < 187);
  CHECK(j["parameters"]["cohesion_Pa"]["ci95_high"].get<double>() > 187);
  CHECK(!names(j, "dilatancy"));  // the bed followed the DEM's own packing
}

TEST_CASE("cohesion in τ/σ and a packing looser than the DEM's in the bed height are named together",
          "[cli][dryrun][effects]") {
  // Two effects on two measurements: cohesion raises τ/σ as 1/σ, the looser packing lifts the bed.
  // Neither law can explain the other's residual, so they are not rivals (a tie would make the
  // verdict unidentifiable): the first is named and the second earns its place beside it. Capillary
  // bridges do both in the DEM (test_cli_confirm_dem.cpp).
  const auto plan = plan_at(3);
  const std::string effect = "--effect capillary_cohesion:wet_contact_share=0.3";
  const auto j = dry_run_and_diagnose(
      "cohesion-looser", looser_curve(),
      {{plan, effect}, {plan, effect + " --added-load-N 12"}, {plan, effect + " --added-load-N 30"}}, flat_curve);
  INFO(j.dump(1).substr(0, 3000));
  CHECK(j["verdict"] == "effect");
  CHECK(j["effects"].size() == 2);
  CHECK(names(j, "capillary_cohesion"));
  CHECK(names(j, "dilatancy"));
  REQUIRE(j["parameters"].contains("cohesion_Pa"));
  CHECK(j["parameters"]["cohesion_Pa"]["ci95_low"].get<double>() < 187);
  CHECK(j["parameters"]["cohesion_Pa"]["ci95_high"].get<double>() > 187);
  // Δφ/ΔI: the stated loosening reaches 0.023 at the top rate (I ≈ 0.03 at 8 kPa with the curve's
  // 0.18 mm grains), so a linear law through it has a slope near 0.5-1.
  REQUIRE(j["parameters"].contains("dphi_dI"));
  CHECK(j["parameters"]["dphi_dI"]["value"].get<double>() > 0.2);
  CHECK(j["parameters"]["dphi_dI"]["value"].get<double>() < 2.0);
}

TEST_CASE("a loaded seal concealed in dry runs at two bed heights is named seal_friction", "[cli][dryrun][effects]") {
  const auto j = dry_run_and_diagnose("seal", flat_curve,
                                      {{plan_at(3), "--effect seal_friction"}, {plan_at(5), "--effect seal_friction"}});
  INFO(j.dump(1).substr(0, 3000));
  CHECK(j["verdict"] == "effect");
  CHECK(names(j, "seal_friction"));
  CHECK(j["fit_after"]["rmse"].get<double>() < j["fit_before"]["rmse"].get<double>());
}
