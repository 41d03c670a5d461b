// Cases: drawn as specified, reproducible from their seed, written with the truth apart, read back
// through the forcelog reader unchanged, and reducible whatever the effect and design.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "forcelog/read.hpp"
#include "prove/case.hpp"
#include "reduction/reduce.hpp"
#include "synthetic_test_curve.hpp"

using namespace rheo;
using namespace rheo::prove;

namespace {

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "prove" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("the catalogue has the 17 effect ids with ranges and designs that exist", "[prove]") {
  const auto& cat = effect_catalogue();
  REQUIRE(cat.size() == 17);
  std::set<std::string> designs(design_names().begin(), design_names().end());
  for (const auto& e : cat) {
    INFO(e.id);
    CHECK(e.size_min > 0);
    CHECK(e.size_max > e.size_min);
    CHECK(designs.count(e.identifying_design));
    CHECK((e.blind_design.empty() || designs.count(e.blind_design)));
    CHECK(!e.size_parameter.empty());
  }
  CHECK_THROWS_AS(effect_info("telepathy"), std::invalid_argument);
}

TEST_CASE("draw_cases: at least 20 % nulls, every effect, sizes in range, mostly identifying designs", "[prove]") {
  const auto specs = draw_cases(100, 42);
  REQUIRE(specs.size() == 100);
  int nulls = 0, identifying = 0, effects = 0;
  std::set<std::string> seen, seeds;
  for (const auto& s : specs) {
    seeds.insert(std::to_string(s.seed));
    if (s.effect == "none") {
      ++nulls;
      continue;
    }
    ++effects;
    seen.insert(s.effect);
    const auto& info = effect_info(s.effect);
    CHECK(s.size >= info.size_min);
    CHECK(s.size <= info.size_max);
    identifying += s.design == info.identifying_design;
  }
  CHECK(nulls >= 20);
  CHECK(seen.size() == 17);
  CHECK(identifying > effects / 2);
  CHECK(identifying < effects);  // some designs on purpose blind
  CHECK(seeds.size() == 100);
  CHECK(to_json(draw_cases(10, 42)[3]) == to_json(draw_cases(10, 42)[3]));
  const auto only = draw_cases(10, 1, {"motor_slip"});
  for (const auto& s : only) CHECK((s.effect == "motor_slip" || s.effect == "none"));
}

TEST_CASE("a case is reproducible from its seed and changes with it", "[prove]") {
  const auto curve = test::synthetic_test_curve();
  const auto rig = test::test_rig();
  CaseSpec spec{"capillary_cohesion", 200, "sigma_series", 1234};
  const auto a = make_case(spec, curve, rig), b = make_case(spec, curve, rig);
  REQUIRE(a.logs.size() == 3);
  for (std::size_t k = 0; k < a.logs.size(); ++k) {
    CHECK(a.logs[k].Ft_N == b.logs[k].Ft_N);
    CHECK(a.logs[k].Fn_N == b.logs[k].Fn_N);
    CHECK(a.logs[k].delta_mm == b.logs[k].delta_mm);
  }
  CHECK(to_json(a.truth) == to_json(b.truth));
  CHECK(a.truth.identifiable);
  CHECK(a.truth.size_parameter == "cohesion_Pa");
  spec.seed = 1235;
  CHECK(make_case(spec, curve, rig).logs[0].Ft_N != a.logs[0].Ft_N);

  const auto blind = make_case({"capillary_cohesion", 200, "standard", 9}, curve, rig);
  CHECK_FALSE(blind.truth.identifiable);
  REQUIRE(blind.truth.expected.size() == 2);
  CHECK(blind.truth.expected[1].verdict == "unidentifiable");
  CHECK(make_case({"rolling_resistance", 0.05, "standard", 9}, curve, rig).truth.identifiable == false);
  CHECK_THROWS_AS(make_case({"capillary_cohesion", -1, "standard", 9}, curve, rig), std::invalid_argument);

  // Its footprint decides whether it can be seen at all: a tiny weakening hides in the scatter.
  CHECK(a.truth.detectable);
  CHECK(a.truth.signal_ratio > 0.003);
  const auto tiny = make_case({"centrifugal_vibration", 0.003, "two_heights", 9}, curve, rig);
  CHECK(tiny.truth.design_separates);
  CHECK_FALSE(tiny.truth.detectable);
  CHECK_FALSE(tiny.truth.identifiable);
  CHECK(tiny.truth.signal_ratio < 0.003);
  CHECK(std::any_of(tiny.truth.expected.begin(), tiny.truth.expected.end(),
                    [](const auto& e) { return e.verdict == "none"; }));
  const auto big = make_case({"centrifugal_vibration", 0.08, "two_heights", 9}, curve, rig);
  CHECK(big.truth.identifiable);
  CHECK(big.truth.signal_ratio > 0.01);
  CHECK_THROWS_AS(make_case({"capillary_cohesion", 1, "no_such_design", 9}, curve, rig), std::invalid_argument);

  // A drift at the top of its range on the drift check: found through its own zero's wander (the
  // room's temperature through the cell's coefficient, 0.004-0.02 N/√h, counted as noise).
  const auto drift = make_case({"load_cell_drift", 0.5, "drift_check", 9}, curve, rig);
  const double walk = drift.truth.parameters.at("drift_walk_N_per_sqrt_h");
  CHECK(walk >= 0.004);
  CHECK(walk <= 0.02);
  CHECK(drift.truth.detectable);
  CHECK(drift.truth.identifiable);
  // One fill swept up once cannot tell a drift from a rate law: the same drift is below the limit.
  CHECK_FALSE(make_case({"load_cell_drift", 0.5, "single_rep_up", 9}, curve, rig).truth.detectable);
}

TEST_CASE("write_case keeps the truth in its own file and the logs read back unchanged", "[prove]") {
  const auto curve = test::synthetic_test_curve();
  const auto rig = test::test_rig();
  const auto c = make_case({"frictional_heating", 0.004, "heating_check", 77}, curve, rig);
  const auto dir = temp_dir("write_case");
  write_case(c, dir);
  REQUIRE(std::filesystem::exists(dir / "truth.json"));
  REQUIRE(std::filesystem::exists(dir / "case.json"));
  REQUIRE(std::filesystem::exists(dir / "log1.csv"));
  CHECK_FALSE(std::filesystem::exists(dir / "log2.csv"));
  // Nothing a diagnosis reads names the effect.
  for (const auto* name : {"log1.csv", "case.json"}) {
    const std::string text = slurp(dir / name);
    CHECK(text.find("frictional_heating") == std::string::npos);
    CHECK(text.find("truth") == std::string::npos);
    CHECK(text.find("dratio") == std::string::npos);
  }
  const auto truth = truth_from_json(nlohmann::json::parse(slurp(dir / "truth.json")));
  CHECK(truth.effect == "frictional_heating");
  CHECK(truth.size == 0.004);
  CHECK(truth.identifiable);
  CHECK(to_json(truth) == to_json(c.truth));

  const auto back = forcelog::read_forcelog(dir / "log1.csv");
  const auto& orig = c.logs[0];
  CHECK(back.rows() == orig.rows());
  CHECK(back.t_s == orig.t_s);
  CHECK(back.Fn_N == orig.Fn_N);
  CHECK(back.Ft_N == orig.Ft_N);
  CHECK(back.delta_mm == orig.delta_mm);
  CHECK(back.n_rpm == orig.n_rpm);
  CHECK(back.phase == orig.phase);
  CHECK(back.setpoint_rpm == orig.setpoint_rpm);
  CHECK(back.rep == orig.rep);
  CHECK(back.extra == orig.extra);
  CHECK(back.columns == orig.columns);
  CHECK(back.moisture_pct == orig.moisture_pct);
}

TEST_CASE("every effect under each of its designs, and a null under every design, reduces", "[prove]") {
  const auto curve = test::synthetic_test_curve();
  const auto rig = test::test_rig();
  std::vector<CaseSpec> specs;
  std::uint64_t seed = 500;
  for (const auto& e : effect_catalogue()) {
    specs.push_back({e.id, e.size_max, e.identifying_design, ++seed});
    if (!e.blind_design.empty()) specs.push_back({e.id, e.size_max, e.blind_design, ++seed});
  }
  for (const auto& d : design_names()) specs.push_back({"none", 0, d, ++seed});
  for (const auto& spec : specs) {
    INFO(spec.effect << " under " << spec.design);
    const auto c = make_case(spec, curve, rig);
    REQUIRE_FALSE(c.logs.empty());
    for (const auto& log : c.logs) {
      reduction::LogReduction r;
      REQUIRE_NOTHROW(r = reduction::reduce_log(log, rig));
      CHECK(r.points.size() == 8);
    }
  }
}

TEST_CASE("the bundled DEM curve reads and drives a case", "[prove]") {
  const auto curve = read_bed_curve(std::string(RHEO_SOURCE_DIR) + "/examples/dem-opalinski-2016-14pct.json");
  CHECK(curve.points.size() == 8);
  CHECK(curve.sigma_Pa == Approx(8000).margin(100));
  CHECK(curve.min_rate_per_s() == 3);
  CHECK(curve.max_rate_per_s() == 600);
  CHECK(curve.points.front().solid_fraction > 0.7);
  const auto rig = test::test_rig();
  const auto c = make_case({"none", 0, "sigma_series", 3}, curve, rig);
  for (const auto& log : c.logs) CHECK(reduction::reduce_log(log, rig).points.size() == 8);
  CHECK_THROWS(bed_curve_from_json(nlohmann::json::array(), "empty"));
  CHECK_THROWS(bed_curve_from_json(nlohmann::json::parse(R"([{"gamma_dot_per_s": 5, "ratio": 0.3}])"), "no sigma"));
}

TEST_CASE("a level the calibration and the fills absorb is below the limit on every design", "[prove]") {
  // Rolling resistance raises τ/σ alike at every rate and loosens the sheared bed. The offset
  // passes through the cell's settling lag as the effect does, and each fill's dilation from rest
  // scatters, so the first speed of a fill, still settling, shows neither.
  const auto curve = test::synthetic_test_curve();
  const auto rig = test::test_rig();
  for (const char* design : {"standard", "two_heights", "sigma_series"})
    for (std::uint64_t seed : {9u, 10u, 11u}) {
      const auto c = make_case({"rolling_resistance", 0.15, design, seed}, curve, rig);
      INFO(design << " seed " << seed << ": λ " << c.truth.signal_noncentrality << " (heights "
                  << c.truth.signal_noncentrality_delta << ")");
      CHECK(c.truth.signal_noncentrality < 25);
      CHECK_FALSE(c.truth.detectable);
    }
}

TEST_CASE("a design separates an effect from its look-alikes only where their footprints differ at its size",
          "[prove]") {
  const auto curve = test::synthetic_test_curve();
  const auto rig = test::test_rig();
  // Seed 10 draws a rate-limited bridge formation: at 30 Pa cohesion fading with I mimics it
  // within the noise (the truth's search leaves λ ≈ 4.5), at 900 Pa nothing does (≈ 1600).
  std::vector<double> lambda;
  for (double size : {30.0, 900.0}) {
    const auto c = make_case({"capillary_cohesion", size, "sigma_series", 10}, curve, rig);
    INFO(size << " Pa: λ " << c.truth.signal_noncentrality << ", against " << c.truth.closest_look_alike << " "
              << c.truth.separation_noncentrality);
    CHECK(c.truth.detectable);
    CHECK(c.truth.design_separates);
    lambda.push_back(c.truth.separation_noncentrality);
    if (size == 900.0) {
      CHECK(c.truth.separated);
      CHECK(c.truth.identifiable);
    } else {
      CHECK_FALSE(c.truth.separated);
      CHECK_FALSE(c.truth.identifiable);
      CHECK(c.truth.closest_look_alike != "");
      CHECK(std::any_of(c.truth.expected.begin(), c.truth.expected.end(), [](const auto& e) {
        return e.verdict == "unidentifiable" && e.effect == "capillary_cohesion";
      }));
    }
  }
  CHECK(lambda[1] > 4 * lambda[0]);
}
