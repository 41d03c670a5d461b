// Reading design files: the agreed format, the points of each kind of design in parameter units,
// and bad files refused naming the file, the line, the key and what was expected.
#include "sweep/design.hpp"

#include <catch2/catch.hpp>
#include <string>

#include "core/error.hpp"

using namespace rheo::sweep;
using Catch::Matchers::Contains;

namespace {

const std::string good = R"(
[sweep]
name = "opalinski-2016-emulator"
design = "sobol"
points = 4
seed = 1
dem_seeds = [1, 2]
rates_per_s = [5, 20, 60]
normal_stress_Pa = [4000, 16000]
[numerics]
particles = 400
kappa = 1000
force = true
max-strain = 1.0
[free.mu]
low = 0.1
high = 0.9
[free.mu-rol]
low = 0.0
high = 0.5
[free.damping]
low = 0.0
high = 0.8
)";

std::string error_of(const std::string& text) {
  try {
    parse_design(text, "d.toml");
  } catch (const rheo::InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("a design file is read with its free parameters in the file's order and its overrides") {
  const auto d = parse_design(good, "d.toml");
  CHECK(d.name == "opalinski-2016-emulator");
  CHECK(d.kind == DesignKind::sobol);
  CHECK(d.point_count == 4);
  CHECK(d.seed == 1);
  CHECK(d.dem_seeds == std::vector<std::uint64_t>{1, 2});
  CHECK(d.rates_per_s == std::vector<double>{5, 20, 60});
  CHECK(d.normal_stresses_Pa == std::vector<double>{4000, 16000});
  REQUIRE(d.free.size() == 3);
  CHECK(d.free[0].name == "mu");  // not alphabetical (damping, mu, mu-rol): the file's order
  CHECK(d.free[1].name == "mu-rol");
  CHECK(d.free[2].name == "damping");
  CHECK(d.overrides.particles == 400);
  CHECK(d.overrides.kappa == 1000);
  CHECK(d.overrides.force);
  CHECK(d.overrides.numbers.at("--max-strain") == 1.0);
  CHECK(d.sha256.size() == 64);
  // Sobol points 1..4 (seed = 1 skips the centre) scaled onto the ranges: the second point of the
  // sequence is (3/4, 1/4, 1/4) -> mu = 0.1 + 0.75 * 0.8 = 0.7, mu-rol = 0.125, C = 0.2.
  const auto points = design_points(d);
  REQUIRE(points.size() == 4);
  CHECK(points[0][0] == Approx(0.7));
  CHECK(points[0][1] == Approx(0.125));
  CHECK(points[0][2] == Approx(0.2));
}

TEST_CASE("a Latin hypercube design scales to the ranges and a points design keeps its rows") {
  auto lhs = parse_design(replaced(good, "design = \"sobol\"", "design = \"lhs\""), "d.toml");
  const auto points = design_points(lhs);
  REQUIRE(points.size() == 4);
  for (const auto& p : points) {
    CHECK(p[0] >= 0.1);
    CHECK(p[0] < 0.9);
    CHECK(p[2] >= 0.0);
    CHECK(p[2] < 0.8);
  }
  const std::string explicit_rows = R"(
[sweep]
name = "two points"
design = "points"
dem_seeds = [3]
rates_per_s = [100]
normal_stress_Pa = [8000]
[[point]]
mu-rol = 0.1
mu = 0.5
[[point]]
mu-rol = 0.2
mu = 0.3
)";
  const auto d = parse_design(explicit_rows, "p.toml");
  CHECK(d.kind == DesignKind::points);
  CHECK(d.point_count == 2);
  REQUIRE(d.free.size() == 2);
  CHECK(d.free[0].name == "mu-rol");  // the first row's order
  CHECK(d.free[0].low == 0.1);        // without [free] the ranges are the rows'
  CHECK(d.free[0].high == 0.2);
  CHECK(design_points(d) == std::vector<std::vector<double>>{{0.1, 0.5}, {0.2, 0.3}});
}

TEST_CASE("bad design files are refused naming the file, the key and what was expected") {
  CHECK_THAT(error_of(replaced(good, "design = \"sobol\"", "design = \"grid\"")),
             Contains("d.toml:4") && Contains("sweep.design") && Contains("\"sobol\", \"lhs\" or \"points\""));
  CHECK_THAT(error_of(replaced(good, "points = 4", "points = 0")), Contains("sweep.points") && Contains("[1, 100000]"));
  CHECK_THAT(error_of(replaced(good, "low = 0.1\nhigh = 0.9", "low = 0.9\nhigh = 0.1")),
             Contains("free.mu") && Contains("low < high") && Contains("low = 0.9"));
  CHECK_THAT(error_of(replaced(good, "[free.mu]", "[free.friction]")),
             Contains("free.friction") && Contains("unknown parameter"));
  CHECK_THAT(error_of(replaced(good, "rates_per_s = [5, 20, 60]", "rates_per_s = [5, -20, 60]")),
             Contains("sweep.rates_per_s") && Contains("> 0") && Contains("-20"));
  CHECK_THAT(error_of(replaced(good, "dem_seeds = [1, 2]", "dem_seeds = [1, 1]")),
             Contains("sweep.dem_seeds") && Contains("twice"));
  CHECK_THAT(error_of(replaced(good, "dem_seeds = [1, 2]\n", "")), Contains("sweep.dem_seeds") && Contains("missing"));
  CHECK_THAT(error_of(replaced(good, "particles = 400", "particles = 400.5")),
             Contains("numerics.particles") && Contains("integer"));
  CHECK_THAT(error_of(replaced(good, "kappa = 1000", "kappa = -1")),
             Contains("numerics.kappa") && Contains("positive"));
  CHECK_THAT(error_of(replaced(good, "kappa = 1000", "seed = 4")), Contains("numerics.seed") && Contains("dem_seeds"));
  CHECK_THAT(error_of(replaced(good, "kappa = 1000", "mu = 0.3")), Contains("free.mu") && Contains("[numerics] too"));
  CHECK_THAT(error_of(replaced(good, "kappa = 1000", "stifness = 2")),
             Contains("numerics.stifness") && Contains("unknown key"));
  CHECK_THAT(error_of(good + "[[point]]\nmu = 0.5\n"), Contains("point") && Contains("design = \"points\""));
  CHECK_THAT(error_of(good + "[extra]\na = 1\n"), Contains("extra") && Contains("unknown entry"));
  CHECK_THAT(error_of("[sweep\n"), Contains("d.toml:1") && Contains("not valid TOML"));
  const std::string rows = R"(
[sweep]
name = "p"
design = "points"
dem_seeds = [1]
rates_per_s = [100]
normal_stress_Pa = [8000]
[free.mu]
low = 0.1
high = 0.9
[[point]]
mu = 0.95
)";
  CHECK_THAT(error_of(rows),
             Contains("d.toml:12") && Contains("point[1].mu") && Contains("[0.1, 0.9]") && Contains("0.95"));
  CHECK_THAT(error_of(replaced(rows, "mu = 0.95", "mu-rol = 0.1")), Contains("point[1].mu") && Contains("missing"));
}
