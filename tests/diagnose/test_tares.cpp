// The tares' bound on a zero drift: hand-made fills with known shifts.
#include <catch2/catch.hpp>

#include "diagnose/tares.hpp"

using namespace rheo::diagnose;

namespace {

// One visit per tare speed and fill: each fill's own tare at `rpm`, read `Ft_N` at `t_s`.
void add_visit(VisitColumns& v, int log, int rep, double rpm, double Ft_N, double t_s, bool own = true) {
  v.ratio.push_back(0.35);
  v.log.push_back(log);
  v.rep.push_back(rep);
  v.setpoint_rpm.push_back(rpm);
  v.tare_lower_rpm.push_back(rpm);
  v.tare_upper_rpm.push_back(rpm);
  v.tare_Ft_N.push_back(Ft_N);
  v.tare_t_s.push_back(t_s);
  v.tare_own.push_back(own ? 1 : 0);
}

}  // namespace

TEST_CASE("the tares of two fills bound the zero drift by the shift between them", "[diagnose]") {
  VisitColumns v;
  const double seal[] = {0.30, 0.35, 0.48};
  const double rpm[] = {5, 40, 125};
  for (int k = 0; k < 3; ++k) {
    add_visit(v, 0, 1, rpm[k], seal[k], 900 + 10 * k);
    add_visit(v, 0, 2, rpm[k], seal[k] + 0.03, 2100 + 10 * k);  // the zero rose 0.03 N in 1200 s
  }
  const auto shift = zero_shift_between_fills(v);
  REQUIRE(shift);
  CHECK(shift->fill_pairs == 1);
  // Equal shifts at every speed: the SE floor 0.002 N. Bound 2 (0.03 + 4 * 0.002) N / (1/3 h).
  CHECK(shift->rate_bound_N_per_h == Approx(2 * (0.03 + 4 * 0.002) * 3));

  // Shifts that differ between speeds are known less well: SE = SD / √3 of 0.02, 0.03, 0.04.
  VisitColumns w;
  for (int k = 0; k < 3; ++k) {
    add_visit(w, 0, 1, rpm[k], seal[k], 900);
    add_visit(w, 0, 2, rpm[k], seal[k] + 0.02 + 0.01 * k, 2100);
  }
  const double se = 0.01 / std::sqrt(3.0);
  CHECK(zero_shift_between_fills(w)->rate_bound_N_per_h == Approx(2 * (0.03 + 4 * se) * 3));
}

TEST_CASE("no bound without two own tares at common speeds in consecutive fills of one log", "[diagnose]") {
  VisitColumns one_fill;
  add_visit(one_fill, 0, 1, 5, 0.3, 900);
  add_visit(one_fill, 0, 1, 40, 0.35, 910);
  CHECK_FALSE(zero_shift_between_fills(one_fill));

  VisitColumns two_logs;  // one fill in each of two logs: not the same zero history
  add_visit(two_logs, 0, 1, 5, 0.3, 900);
  add_visit(two_logs, 0, 1, 40, 0.35, 910);
  add_visit(two_logs, 1, 1, 5, 0.5, 900);
  add_visit(two_logs, 1, 1, 40, 0.55, 910);
  CHECK_FALSE(zero_shift_between_fills(two_logs));

  VisitColumns interpolated;  // tares from first and last only: not a fill's own at that speed
  for (int rep = 1; rep <= 2; ++rep) {
    add_visit(interpolated, 0, rep, 5, 0.3, 900.0 * rep, false);
    add_visit(interpolated, 0, rep, 40, 0.35, 900.0 * rep + 10, false);
  }
  CHECK_FALSE(zero_shift_between_fills(interpolated));
}
