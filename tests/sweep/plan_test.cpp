// The runs of a sweep: one per point, normal stress and seed, each config built as `rheo
// simulate` would build it, and the identity that recognises a run already stored.
#include "sweep/plan.hpp"

#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "sim/curve.hpp"

using namespace rheo::sweep;
using Catch::Matchers::Contains;

namespace {

const std::string design_text = R"(
[sweep]
name = "plan test"
design = "points"
dem_seeds = [1, 5]
rates_per_s = [50, 150]
normal_stress_Pa = [2000, 8000]
[numerics]
particles = 400
strip-length-mm = 3
kappa = 1000
[[point]]
mu = 0.3
damping = 0.1
[[point]]
mu = 0.6
damping = 0.2
)";

}  // namespace

TEST_CASE("plan_sweep makes one run per point, normal stress and seed, with every value applied") {
  const auto plan = plan_sweep(parse_design(design_text, "p.toml"), {"", 29.8, std::nullopt});
  REQUIRE(plan.runs.size() == 2 * 2 * 2);
  const auto& r = plan.runs[5];  // point 2 (index 1), sigma 2000 (index 0), seed 5 (index 1)
  CHECK(r.index == 5);
  CHECK(r.point == 1);
  CHECK(r.normal_stress_Pa == 2000);
  CHECK(r.dem_seed == 5);
  CHECK(r.config.material.friction == 0.6);
  CHECK(r.config.material.local_damping == 0.2);
  CHECK(r.config.cell.normal_stress_Pa == 2000);
  CHECK(r.config.numerics.seed == 5);
  CHECK(r.config.cell.particles == 400);
  CHECK(r.config.cell.strip_length_mm == 3);
  // kappa is aimed at after sigma_n is set: every run has kappa = 1000 at its own sigma_n.
  for (const auto& run : plan.runs)
    CHECK(rheo::sim::stiffness_number(run.config.material, run.config.numerics, run.normal_stress_Pa) ==
          Approx(1000).epsilon(1e-9));
  CHECK(plan.runs[0].config.numerics.stiffness_scale != plan.runs[2].config.numerics.stiffness_scale);
  // The stored parameters are sim::parameters_json plus the sweep block.
  auto without_sweep = r.parameters;
  without_sweep.erase("sweep");
  CHECK(without_sweep == rheo::sim::parameters_json(r.config));
  CHECK(r.parameters["sweep"]["name"] == "plan test");
  CHECK(r.parameters["sweep"]["point"] == 1);
  CHECK(r.parameters["sweep"]["design_sha256"] == plan.design.sha256);
  CHECK(r.parameters["sweep"]["free"]["mu"] == 0.6);
}

TEST_CASE("a run's identity ignores which sweep asked for it and the thread count, not its physics or rates") {
  const auto plan = plan_sweep(parse_design(design_text, "p.toml"), {"", 29.8, std::nullopt});
  const auto& run = plan.runs[0];
  auto other_sweep = run.parameters;
  other_sweep["sweep"]["name"] = "another sweep";
  other_sweep["sweep"]["point"] = 17;
  CHECK(run_identity(other_sweep, plan.rates_per_s) == run.identity);
  auto no_sweep = run.parameters;
  no_sweep.erase("sweep");  // as `rheo simulate --db` stores it
  CHECK(run_identity(no_sweep, plan.rates_per_s) == run.identity);
  auto threads = run.parameters;
  threads["numerics"]["threads"] = 4;
  CHECK(run_identity(threads, plan.rates_per_s) == run.identity);
  auto friction = run.parameters;
  friction["material"]["mu"] = 0.31;
  CHECK(run_identity(friction, plan.rates_per_s) != run.identity);
  CHECK(run_identity(run.parameters, {50, 150, 300}) != run.identity);
  CHECK(run_identity(run.parameters, {150, 50}) != run.identity);  // sheared in the other order
  // A stored record is recognised through its result's rates.
  const nlohmann::json result = {{"points", {{{"gamma_dot_per_s", 50}}, {{"gamma_dot_per_s", 150}}}}};
  CHECK(stored_run_identity("dem-shear-cell-2d", run.parameters.dump(), result.dump()) == run.identity);
  CHECK(stored_run_identity("bed_model", run.parameters.dump(), result.dump()).empty());
  // All runs differ from one another.
  for (std::size_t a = 0; a < plan.runs.size(); ++a)
    for (std::size_t b = a + 1; b < plan.runs.size(); ++b) CHECK(plan.runs[a].identity != plan.runs[b].identity);
}

TEST_CASE("plan_sweep refuses a design value the DEM refuses, naming the design file and the point") {
  std::string text = design_text;
  text.replace(text.find("damping = 0.2"), 13, "damping = 1.5");
  try {
    plan_sweep(parse_design(text, "p.toml"), {"", 29.8, std::nullopt});
    FAIL("accepted a damping of 1.5");
  } catch (const rheo::InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains("p.toml point 2") && Contains("damping"));
  }
}
