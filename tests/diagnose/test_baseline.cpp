#include <catch2/catch.hpp>
#include <cmath>

#include "diagnose/baseline.hpp"
#include "visit_level_generator.hpp"

using namespace rheo::diagnose;

namespace {
VisitColumns one_visit(double gamma, double sigma) {
  VisitColumns v;
  v.ratio = {0.3};
  v.ratio_se = {0.001};
  v.gamma_dot_per_s = {gamma};
  v.sigma_Pa = {sigma};
  v.log = {0};
  v.fill = {0};
  v.fills = 1;
  v.logs = 1;
  v.setpoint_rpm = {10};
  v.log_sources = {"a.csv"};
  return v;
}
SimulatedCurve two_point_curve() {
  SimulatedCurve c;
  c.source = "c.json";
  c.sigma_Pa = 8000;
  c.points = {{10, 0.30, 0, 0}, {100, 0.40, 0, 0}};
  return c;
}
}  // namespace

TEST_CASE("a curve is interpolated linearly in log rate at the same inertial number", "[diagnose][baseline]") {
  // At σ_n = 2 σ_sim the same I needs the curve's rate γ̇ √(1/2): γ̇ = 10 √2 maps to 10 exactly.
  const auto v = one_visit(10 * std::sqrt(2.0), 16000);
  const Baseline b({two_point_curve()}, {0}, v);
  CHECK(b.mapped_rate(0, 10 * std::sqrt(2.0)) == Approx(10.0).epsilon(1e-12));
  CHECK(b.ratio_at(0, 10 * std::sqrt(2.0)) == Approx(0.30).epsilon(1e-12));
  // Halfway in log between 10 and 100 (√1000 = 31.6) at σ_sim: 0.35.
  const auto w = one_visit(std::sqrt(1000.0), 8000);
  const Baseline b2({two_point_curve()}, {0}, w);
  CHECK(b2.ratio_at(0, std::sqrt(1000.0)) == Approx(0.35).epsilon(1e-12));
  CHECK(b2.inertial_number(0, 100) == Approx(100 * 0.3e-3 * std::sqrt(1450 / 8000.0)).epsilon(1e-12));
}

TEST_CASE("the curve's standard errors give the simulation's variance at a visit, none without them",
          "[diagnose][baseline]") {
  auto c = two_point_curve();
  c.points[0].ratio_se = 0.01;
  c.points[1].ratio_se = 0.02;
  // Halfway in log: Var(0.5 s_10 + 0.5 s_100) = 0.25 (1e-4 + 4e-4) = 1.25e-4.
  const auto mid = one_visit(std::sqrt(1000.0), 8000);
  CHECK(Baseline({c}, {0}, mid).ratio_variance_at(0, std::sqrt(1000.0)) == Approx(1.25e-4).epsilon(1e-12));
  // At a point, that point's own variance; below the curve the first point's.
  CHECK(Baseline({c}, {0}, mid).ratio_variance_at(0, 100) == Approx(4e-4).epsilon(1e-12));
  CHECK(Baseline({c}, {0}, mid).ratio_variance_at(0, 5) == Approx(1e-4).epsilon(1e-12));
  // One point without an SE: the curve gives none.
  c.points[1].ratio_se = 0;
  CHECK(Baseline({c}, {0}, mid).ratio_variance_at(0, std::sqrt(1000.0)) == 0.0);
}

TEST_CASE("a curve is never extrapolated above its highest rate", "[diagnose][baseline]") {
  const auto v = one_visit(150, 8000);
  const Baseline b({two_point_curve()}, {0}, v);
  REQUIRE_THROWS_WITH(b.check_coverage(v), Catch::Contains("a.csv") && Catch::Contains("above its highest rate"));
}

TEST_CASE("below the lowest point the plateau is held only where the flow is quasi-static", "[diagnose][baseline]") {
  // γ̇ 5 1/s, d 0.3 mm, ρ 1450, σ 8 kPa: I = 6.4e-4 < 1e-3, held.
  auto v = one_visit(5, 8000);
  Baseline b({two_point_curve()}, {0}, v);
  REQUIRE_NOTHROW(b.check_coverage(v));
  CHECK(b.ratio_at(0, 5) == Approx(0.30));
  // With 3 mm grains the same rate is I = 6.4e-3: refused.
  v.particle_d_mm = 3.0;
  Baseline b3({two_point_curve()}, {0}, v);
  REQUIRE_THROWS_WITH(b3.check_coverage(v), Catch::Contains("not quasi-static"));
}
