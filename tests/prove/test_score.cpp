// Scoring against hand-made diagnosis JSON (the fields of diagnose::to_json).
#include <catch2/catch.hpp>

#include "prove/score.hpp"

using namespace rheo::prove;
using nlohmann::json;

namespace {

Truth truth(const std::string& effect, double size, bool identifiable = true, const std::string& parameter = "") {
  Truth t;
  t.effect = effect;
  t.size = size;
  t.identifiable = identifiable;
  t.size_parameter = parameter;
  t.design = "hand-made";
  return t;
}

json diagnosis(const std::string& verdict, std::vector<std::string> effects = {}, json parameters = json::object()) {
  return {{"verdict", verdict}, {"effects", effects}, {"parameters", parameters}};
}

}  // namespace

TEST_CASE("right and wrong, case by case", "[prove]") {
  CHECK(score_case(truth("none", 0), diagnosis("none")).right);
  CHECK_FALSE(score_case(truth("none", 0), diagnosis("effect", {"motor_slip"})).right);
  CHECK_FALSE(score_case(truth("none", 0), diagnosis("unidentifiable", {"motor_slip", "wall_slip"})).right);
  CHECK(score_case(truth("motor_slip", 0.3), diagnosis("effect", {"motor_slip", "wall_slip"})).right);
  CHECK_FALSE(score_case(truth("motor_slip", 0.3), diagnosis("effect", {"wall_slip", "motor_slip"})).right);
  CHECK_FALSE(score_case(truth("motor_slip", 0.3), diagnosis("none")).right);
  // Unidentifiable naming the truth is right only where the design could not identify it.
  CHECK(score_case(truth("capillary_cohesion", 100, false),
                   diagnosis("unidentifiable", {"cohesive_rheology", "capillary_cohesion"}))
            .right);
  CHECK_FALSE(score_case(truth("capillary_cohesion", 100, true),
                         diagnosis("unidentifiable", {"cohesive_rheology", "capillary_cohesion"}))
                  .right);
  CHECK_FALSE(
      score_case(truth("capillary_cohesion", 100, false), diagnosis("unidentifiable", {"cohesive_rheology"})).right);
  // Naming it outright is right even where the design was blind.
  CHECK(score_case(truth("capillary_cohesion", 100, false), diagnosis("effect", {"capillary_cohesion"})).right);
  const auto named = score_case(truth("wall_slip", 0.1), diagnosis("unidentifiable", {"wall_slip"}));
  CHECK(named.named == "unidentifiable");

  // An effect too small to see: none is acceptable (listed in expected) though not right.
  Truth tiny = truth("centrifugal_vibration", 0.003, false);
  tiny.expected = {{"effect", "centrifugal_vibration"}, {"unidentifiable", "centrifugal_vibration"}, {"none", ""}};
  const auto quiet = score_case(tiny, diagnosis("none"));
  CHECK_FALSE(quiet.right);
  CHECK(quiet.acceptable);
  CHECK_FALSE(score_case(tiny, diagnosis("effect", {"wall_slip"})).acceptable);
}

TEST_CASE("the main parameter's relative error, by name or effect-qualified name", "[prove]") {
  const auto a = score_case(
      truth("capillary_cohesion", 200, true, "cohesion_Pa"),
      diagnosis("effect", {"capillary_cohesion"},
                {{"cohesion_Pa", {{"value", 250.0}, {"ci95_low", 200.0}, {"ci95_high", 300.0}, {"unit", "Pa"}}}}));
  REQUIRE(a.relative_error);
  CHECK(*a.relative_error == Approx(0.25));
  const auto b = score_case(truth("motor_slip", 0.5, true, "slip_rpm_per_N"),
                            diagnosis("effect", {"motor_slip"}, {{"motor_slip.slip_rpm_per_N", 0.4}}));
  REQUIRE(b.estimate);
  CHECK(*b.estimate == Approx(0.4));
  CHECK(*b.relative_error == Approx(0.2));
  const auto c = score_case(truth("motor_slip", 0.5, true, "slip_rpm_per_N"),
                            diagnosis("effect", {"motor_slip"}, {{"something_else", 1.0}}));
  CHECK_FALSE(c.relative_error);
}

TEST_CASE("the score table: accuracy, nulls, confusion, per effect by size", "[prove]") {
  std::vector<Truth> truths = {truth("none", 0),
                               truth("none", 0),
                               truth("none", 0),
                               truth("none", 0),
                               truth("motor_slip", 0.04, true, "slip_rpm_per_N"),
                               truth("motor_slip", 0.9, true, "slip_rpm_per_N"),
                               truth("capillary_cohesion", 500, false, "cohesion_Pa"),
                               truth("wall_slip", 0.2)};
  std::vector<json> diagnoses = {diagnosis("none"),
                                 diagnosis("none"),
                                 diagnosis("none"),
                                 diagnosis("effect", {"load_cell_drift"}),
                                 diagnosis("none"),
                                 diagnosis("effect", {"motor_slip"}, {{"slip_rpm_per_N", {{"value", 0.99}}}}),
                                 diagnosis("unidentifiable", {"capillary_cohesion", "cohesive_rheology"}),
                                 diagnosis("effect", {"shear_localisation"})};
  const json s = score(truths, diagnoses);
  CHECK(s["accuracy"].get<double>() == Approx(5.0 / 8));
  CHECK(s["null_cases"] == 4);
  CHECK(s["null_none_rate"].get<double>() == Approx(0.75));
  CHECK(s["confusion"]["none"]["none"] == 3);
  CHECK(s["confusion"]["none"]["load_cell_drift"] == 1);
  CHECK(s["confusion"]["motor_slip"]["none"] == 1);
  CHECK(s["confusion"]["motor_slip"]["motor_slip"] == 1);
  CHECK(s["confusion"]["capillary_cohesion"]["unidentifiable"] == 1);
  CHECK(s["confusion"]["wall_slip"]["shear_localisation"] == 1);
  REQUIRE(s["cases"].size() == 8);
  for (const auto& c : s["cases"]) {
    CHECK(c.contains("effect"));
    CHECK(c.contains("size"));
    CHECK(c.contains("verdict"));
    CHECK(c.contains("effects"));
    CHECK(c.contains("right"));
  }
  const auto& slip = s["per_effect"]["motor_slip"];
  CHECK(slip["cases"] == 2);
  CHECK(slip["detection_rate"].get<double>() == Approx(0.5));
  CHECK(slip["by_size"][0]["cases"] == 1);  // 0.04 rpm/N: the smallest third of 0.03-1
  CHECK(slip["by_size"][0]["right"] == 0);
  CHECK(slip["by_size"][2]["right"] == 1);
  CHECK(slip["parameter_relative_error_median"].get<double>() == Approx(0.1));
  CHECK_THROWS_AS(score(truths, {}), std::invalid_argument);
}

TEST_CASE("score_cases runs the callback once per case", "[prove]") {
  std::vector<Case> cases(3);
  cases[0].truth = truth("none", 0);
  cases[1].truth = truth("dilatancy", 0.2);
  cases[2].truth = truth("none", 0);
  int calls = 0;
  const json s = score_cases(cases, [&](const Case&) {
    ++calls;
    return diagnosis("none");
  });
  CHECK(calls == 3);
  CHECK(s["accuracy"].get<double>() == Approx(2.0 / 3));
  CHECK(s["null_none_rate"].get<double>() == Approx(1.0));
}
