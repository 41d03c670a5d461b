#include <catch2/catch.hpp>

#include "reduction/tare.hpp"

using namespace rheo::reduction;
using Catch::Matchers::WithinRel;

TEST_CASE("a tare at the same setpoint is used as it is, averaged over its segments") {
  TareTable t(1.0);
  t.add(50, 1, 0.10, 0.40);
  t.add(50.2, 2, 0.20, 0.60);  // same setpoint within half the resolution
  t.add(100, 1, 0.0, 1.0);
  auto m = t.match(50);
  CHECK_FALSE(m.interpolated);
  CHECK_FALSE(m.same_repetition);
  CHECK_THAT(m.Fn_N, WithinRel(0.15, 1e-12));
  CHECK_THAT(m.Ft_N, WithinRel(0.50, 1e-12));
  CHECK(t.points().size() == 2);
  // A repetition that has its own tare uses it; one that has none uses the mean.
  auto own = t.match(50, 2);
  CHECK(own.same_repetition);
  CHECK_THAT(own.Ft_N, WithinRel(0.60, 1e-12));
  auto pooled = t.match(50, 3);
  CHECK_FALSE(pooled.same_repetition);
  CHECK_THAT(pooled.Ft_N, WithinRel(0.50, 1e-12));
}

TEST_CASE("a missing tare is interpolated linearly between its neighbours, and flagged") {
  TareTable t(1.0);
  t.add(100, 1, 0.0, 1.0);
  t.add(50, 1, 0.2, 0.5);
  auto m = t.match(80);
  CHECK(m.interpolated);
  CHECK(m.lower_rpm == 50);
  CHECK(m.upper_rpm == 100);
  CHECK_THAT(m.Ft_N, WithinRel(0.5 + 0.6 * 0.5, 1e-12));
  CHECK_THAT(m.Fn_N, WithinRel(0.2 - 0.6 * 0.2, 1e-12));
}

TEST_CASE("a setpoint outside the tares is refused, naming what exists") {
  TareTable t(1.0);
  t.add(50, 1, 0.2, 0.5);
  t.add(100, 1, 0.0, 1.0);
  CHECK_THROWS_WITH(t.match(20), "no tare brackets 20 rpm (tares recorded at: 50, 100 rpm)");
  CHECK_THROWS_WITH(t.match(300), "no tare brackets 300 rpm (tares recorded at: 50, 100 rpm)");
  TareTable empty(1.0);
  CHECK_THROWS_WITH(empty.match(50), "no tare brackets 50 rpm (tares recorded at: none)");
}

TEST_CASE("in an up-down sweep the way down is corrected by the way down's tare, and the match says when it was") {
  TareTable t(1.0);
  t.add(50, 1, 0.10, 0.40, Leg::up, 100.0);
  t.add(50, 1, 0.12, 0.46, Leg::down, 900.0);
  t.add(50, 2, 0.11, 0.44, Leg::up, 2100.0);
  auto down = t.match(50, 1, Leg::down);
  CHECK(down.same_repetition);
  CHECK_THAT(down.Ft_N, WithinRel(0.46, 1e-12));
  CHECK(down.t_mid_s == 900.0);
  auto up = t.match(50, 1, Leg::up);
  CHECK_THAT(up.Ft_N, WithinRel(0.40, 1e-12));
  // Repetition 2 has no way down: its own repetition's tare still comes first.
  auto rep2_down = t.match(50, 2, Leg::down);
  CHECK(rep2_down.same_repetition);
  CHECK_THAT(rep2_down.Ft_N, WithinRel(0.44, 1e-12));
  auto pooled = t.match(50, 3);
  CHECK_FALSE(pooled.same_repetition);
  CHECK_THAT(pooled.t_mid_s, WithinRel((100.0 + 900.0 + 2100.0) / 3, 1e-12));
}
