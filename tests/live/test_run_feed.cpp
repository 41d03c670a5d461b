// The run engine's observer for the live view: points by the paper's Eqs. 1-4 from the segment
// means once the tare at the same setpoint is in, statuses counted as steps completed, and
// events in words.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "live/run_feed.hpp"

using namespace rheo;
using Catch::Matchers::Contains;

namespace {
profile::RigProfile default_rig() {
  return profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
}
}  // namespace

TEST_CASE("a working speed becomes a point when its tare is recorded, by Eqs. 1-4") {
  const auto rig = default_rig();
  live::LiveFeed feed;
  auto sub = feed.subscribe({.with_history = false});
  live::RunFeed run_feed(feed, rig, /*with_tare=*/true);

  run_feed.on_segment("work", 100, 1, 20.0, 35.0, 3.1, 100);
  run_feed.on_segment("work", 200, 1, 22.0, 38.0, 3.0, 200);
  CHECK(sub.take().points.empty());  // no tare yet: nothing to show

  run_feed.on_segment("tare", 100, 1, 1.5, 4.0, 9.0, 100);
  const auto batch = sub.take();
  REQUIRE(batch.points.size() == 1);
  const auto& p = batch.points.front();
  // By hand from the rig's geometry (mm -> m):
  const auto& g = rig.geometry;
  const double Ro = g.outer_radius_mm / 1000, Ri = g.inner_radius_mm / 1000, L = g.moment_arm_mm / 1000;
  const double area = std::numbers::pi * (Ro * Ro - Ri * Ri);
  const double sigma = (g.plate_weight_N + 20.0 - 1.5) / area;                                       // Eq. 1
  const double tau = 3 * (35.0 - 4.0) * L / (2 * std::numbers::pi * (Ro * Ro * Ro - Ri * Ri * Ri));  // Eq. 3
  const double gamma_dot = std::numbers::pi * g.mean_diameter_mm * (100.0 / 60) / 3.1;               // Eq. 4
  CHECK(p.setpoint_rpm == 100);
  CHECK(p.rep == 1);
  CHECK(p.sigma_Pa == Approx(sigma).epsilon(1e-12));
  CHECK(p.tau_Pa == Approx(tau).epsilon(1e-12));
  CHECK(p.ratio == Approx(tau / sigma).epsilon(1e-12));
  CHECK(p.gamma_dot_per_s == Approx(gamma_dot).epsilon(1e-12));

  // A tare of another repetition does not correct this one's point; the right one does.
  run_feed.on_segment("tare", 200, 2, 1.5, 4.0, 9.0, 200);
  CHECK(sub.take().points.empty());
  run_feed.on_segment("tare", 200, 1, 1.6, 4.2, 9.0, 200);
  CHECK(sub.take().points.size() == 1);
  CHECK(run_feed.points_published() == 2);
}

TEST_CASE("without a tare a working speed is a point at once, uncorrected") {
  const auto rig = default_rig();
  live::LiveFeed feed;
  auto sub = feed.subscribe({.with_history = false});
  live::RunFeed run_feed(feed, rig, /*with_tare=*/false);
  run_feed.on_segment("work", 50, 2, 10.0, 20.0, 3.0, 50);
  const auto batch = sub.take();
  REQUIRE(batch.points.size() == 1);
  const auto& g = rig.geometry;
  const double Ro = g.outer_radius_mm / 1000, Ri = g.inner_radius_mm / 1000, L = g.moment_arm_mm / 1000;
  CHECK(batch.points[0].tau_Pa == Approx(3 * 20.0 * L / (2 * std::numbers::pi * (Ro * Ro * Ro - Ri * Ri * Ri))));
}

TEST_CASE("statuses count completed steps, samples and events pass through") {
  const auto rig = default_rig();
  live::LiveFeed feed;
  auto sub = feed.subscribe({.with_history = false});
  live::RunFeed run_feed(feed, rig, true);
  run::EngineStatus s;
  s.phase = run::StatusPhase::work;
  s.setpoint_rpm = 30;
  s.rep = 2;
  s.reps_total = 3;
  s.step = 5;
  s.steps_total = 26;
  s.time_to_steady_s = 7.0;
  run_feed.on_status(s);
  s.phase = run::StatusPhase::done;
  s.step = 26;
  run_feed.on_status(s);
  run_feed.on_samples({{0.02, 1, 2, 3, 30}, {0.04, 1.5, 2.5, 3.5, 30}});
  run_feed.on_event(run::EventKind::speed_set, R"({"setpoint_rpm":30})");
  run_feed.on_event(run::EventKind::steady, R"({"setpoint_rpm":30,"after_s":21.6})");
  const auto batch = sub.take();
  REQUIRE(batch.statuses.size() == 2);
  CHECK(batch.statuses[0].step == 4);  // in step 5: four done
  CHECK(batch.statuses[1].step == 26);
  CHECK(batch.statuses[0].time_to_steady_s == 7.0);
  REQUIRE(batch.samples.size() == 2);
  CHECK(batch.samples[1].Ft_N == 2.5);
  REQUIRE(batch.events.size() == 1);  // speed_set is on the status line already
  CHECK(batch.events[0].message == "steady at 30 rpm after 22 s");
}

TEST_CASE("engine events read as words") {
  CHECK(live::describe_engine_event("phase", "{}").empty());
  CHECK(live::describe_engine_event("drive_fault", R"({"fault":15,"meaning":"OC5: drive Ixt overload"})") ==
        "drive fault 15: OC5: drive Ixt overload");
  CHECK(live::describe_engine_event("amplifier_gap", R"({"message":"link lost: about 75 samples lost"})") ==
        "link lost: about 75 samples lost");
  CHECK(live::describe_engine_event("speed_estimate", R"({"setpoint_rpm":5,"estimate_rpm":6.3,"error_pct":26})") ==
        "the drive's speed estimate is 6.3 rpm at a setpoint of 5 rpm (+26.0 %)");
  CHECK(live::describe_engine_event("odd", "not json") == "not json");
  // A stored payload of another shape falls back to its text rather than throwing.
  CHECK(live::describe_engine_event("steady", R"({"setpoint_rpm":"fast"})") == R"({"setpoint_rpm":"fast"})");
  CHECK(live::describe_engine_event("drive_inhibited", R"({"reason":"stopped by signal 2"})") ==
        "drive inhibited: stopped by signal 2");
}
