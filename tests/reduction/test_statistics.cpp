#include <catch2/catch.hpp>
#include <vector>

#include "reduction/statistics.hpp"

using namespace rheo::reduction;
using Catch::Matchers::WithinRel;

TEST_CASE("Student-t 97.5 % quantiles match the published table") {
  CHECK_THAT(student_t_975(2), WithinRel(4.302652729749464, 1e-9));
  CHECK_THAT(student_t_975(4), WithinRel(2.776445105197799, 1e-9));
  CHECK_THAT(student_t_975(30), WithinRel(2.042272456301238, 1e-9));
}

TEST_CASE("summary: mean, sample SD and the 95 % confidence half-width") {
  const std::vector<double> v = {10.0, 12.0, 14.0};
  auto s = summarize(v);
  CHECK(s.n == 3);
  CHECK(s.mean == 12.0);
  CHECK_THAT(s.sd, WithinRel(2.0, 1e-12));
  REQUIRE(s.ci95_half);
  // t(0.975, 2) * 2 / sqrt(3) = 4.302652729749464 * 1.1547005383792515
  CHECK_THAT(*s.ci95_half, WithinRel(4.96827542351, 1e-9));
  auto one = summarize(std::vector<double>{5.0});
  CHECK(one.mean == 5.0);
  CHECK(one.sd == 0.0);
  CHECK_FALSE(one.ci95_half);
}

TEST_CASE("one-way ANOVA against the closed form for two numerator degrees of freedom") {
  // Groups {1,2,3},{4,5,6},{7,8,9}: means 2, 5, 8; SSB = 3 (9 + 0 + 9) = 54 (df 2), SSW = 6
  // (df 6), F = 27 / 1 = 27, p = (1 + 2F/6)^(-3) = 10^-3 (F(2, d) survival function).
  auto r = one_way_anova({{1, 2, 3}, {4, 5, 6}, {7, 8, 9}});
  REQUIRE(r);
  CHECK_THAT(r->F, WithinRel(27.0, 1e-12));
  CHECK(r->df_between == 2);
  CHECK(r->df_within == 6);
  CHECK_THAT(r->p_value, WithinRel(0.001, 1e-9));
  CHECK_FALSE(one_way_anova({{1, 2, 3}}));
  CHECK_FALSE(one_way_anova({{1}, {2}}));
  auto same = one_way_anova({{1, 2, 3}, {1, 2, 3}});
  REQUIRE(same);
  CHECK(same->F == 0.0);
  CHECK_THAT(same->p_value, WithinRel(1.0, 1e-12));
}
