#include <catch2/catch.hpp>

#include "reduction/segments.hpp"

using namespace rheo;
using forcelog::Phase;

namespace {
forcelog::ForceLog log_of(const std::vector<double>& n_rpm, const std::vector<Phase>& phase) {
  forcelog::ForceLog log;
  for (std::size_t i = 0; i < n_rpm.size(); ++i) {
    log.t_s.push_back(static_cast<double>(i));
    log.Fn_N.push_back(0);
    log.Ft_N.push_back(0);
    log.delta_mm.push_back(3);
    log.n_rpm.push_back(n_rpm[i]);
    log.phase.push_back(phase[i]);
  }
  return log;
}
}  // namespace

TEST_CASE("segments are maximal runs of one phase and one rounded speed, revisits are repetitions") {
  const Phase W = Phase::work, T = Phase::tare, I = Phase::idle;
  auto log = log_of({10.2, 9.9, 10.1, 20, 20, 0, 10, 10, 10, 20}, {W, W, W, W, W, I, T, T, W, W});
  auto s = reduction::split_segments(log, 1.0);
  REQUIRE(s.size() == 6);
  CHECK(s[0].phase == W);
  CHECK(s[0].setpoint_rpm == 10);
  CHECK(s[0].rows() == 3);
  CHECK(s[0].rep == 1);
  CHECK(s[1].setpoint_rpm == 20);
  CHECK(s[2].phase == I);
  CHECK(s[3].phase == T);
  CHECK(s[3].rep == 1);
  CHECK(s[4].phase == W);
  CHECK(s[4].setpoint_rpm == 10);
  CHECK(s[4].rep == 2);  // second visit of (work, 10 rpm)
  CHECK(s[5].rep == 2);
  CHECK(s[5].end_row == 10);
}

TEST_CASE("a measured speed that wobbles across a rounding boundary does not split the dwell") {
  auto log = log_of({49.4, 49.6, 49.4, 49.7, 49.3, 100.2},
                    {Phase::work, Phase::work, Phase::work, Phase::work, Phase::work, Phase::work});
  log.speed_is_measured = true;
  auto s = reduction::split_segments(log, 1.0);
  REQUIRE(s.size() == 2);
  CHECK(s[0].rows() == 5);
  log.speed_is_measured = false;
  CHECK(reduction::split_segments(log, 1.0).size() > 2);
}

TEST_CASE("the setpoint and rep columns take precedence over the measured speed") {
  auto log = log_of({49, 51, 50, 50}, {Phase::work, Phase::work, Phase::work, Phase::work});
  log.setpoint_rpm = {50, 50, 50, 50};
  log.rep = {1, 1, 2, 2};
  auto s = reduction::split_segments(log, 1.0);
  REQUIRE(s.size() == 2);
  CHECK(s[0].rep == 1);
  CHECK(s[1].rep == 2);
  CHECK(s[1].setpoint_rpm == 50);
}

namespace {
// Work dwells of an up-down sweep (5 10 20 10 5) per fill, then the tares the same way, `fills`
// times; one row per dwell with an idle row between dwells.
forcelog::ForceLog up_down_log(int fills, bool with_rep) {
  const std::vector<double> sweep = {5, 10, 20, 10, 5};
  std::vector<double> n;
  std::vector<Phase> phase;
  std::vector<int> rep;
  for (int f = 1; f <= fills; ++f)
    for (const Phase p : {Phase::work, Phase::tare})
      for (double rpm : sweep) {
        n.insert(n.end(), {rpm, rpm, 0});
        phase.insert(phase.end(), {p, p, Phase::idle});
        rep.insert(rep.end(), {f, f, f});
      }
  auto log = log_of(n, phase);
  if (with_rep) log.rep.assign(rep.begin(), rep.end());
  return log;
}
}  // namespace

TEST_CASE("an up-down sweep keeps its way down apart from its way up, with or without the rep column") {
  using reduction::Leg;
  for (const bool with_rep : {true, false}) {
    INFO("rep column: " << with_rep);
    auto all = reduction::split_segments(up_down_log(2, with_rep), 1.0);
    std::vector<reduction::Segment> work, tare;
    for (const auto& s : all) {
      if (s.phase == Phase::work) work.push_back(s);
      if (s.phase == Phase::tare) tare.push_back(s);
    }
    REQUIRE(work.size() == 10);
    REQUIRE(tare.size() == 10);
    const std::vector<Leg> legs = {Leg::up, Leg::up, Leg::up, Leg::down, Leg::down};
    const std::vector<int> order = {0, 1, 2, 0, 1};
    for (std::size_t i = 0; i < work.size(); ++i) {
      INFO("work segment " << i << " at " << work[i].setpoint_rpm << " rpm");
      CHECK(work[i].rep == static_cast<int>(i / 5) + 1);  // the way down is not the next fill
      CHECK(work[i].leg == legs[i % 5]);
      CHECK(work[i].leg_number == (i % 5 < 3 ? 0 : 1));
      CHECK(work[i].visit_in_leg == order[i % 5]);
      CHECK(tare[i].rep == work[i].rep);
      CHECK(tare[i].leg == work[i].leg);
    }
  }
}

TEST_CASE("without the rep column an up-only plan counts repetitions by revisits, as the spec says") {
  const Phase W = Phase::work, I = Phase::idle;
  auto log = log_of({5, 10, 20, 0, 5, 10, 20, 0, 20}, {W, W, W, I, W, W, W, I, W});
  auto s = reduction::split_segments(log, 1.0);
  REQUIRE(s.size() == 9);
  const std::vector<int> reps = {1, 1, 1, 2, 2, 2, 3};
  std::vector<int> got;
  for (const auto& seg : s)
    if (seg.phase == W) got.push_back(seg.rep);
  // The third fill's single dwell at 20 rpm follows 20 rpm: a revisit, so a new repetition.
  CHECK(got == reps);
  CHECK(s[0].leg == reduction::Leg::up);
  CHECK(s[8].leg == reduction::Leg::single);
}
