// The real run engine and the real drivers against the simulated rig over ptys: a short plan
// must complete, every row must be in the store, and its reduction must return the plant's input.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "plant/bed_model.hpp"
#include "reduction/reduce.hpp"
#include "rig/simulated_rig.hpp"
#include "run/auto_operator.hpp"
#include "run/engine.hpp"
#include "short_plan.hpp"
#include "store/forcelog_io.hpp"

using namespace rheo;

namespace {
using run::AutoOperator;

// A fresh store under test-output/dryrun.
store::Store fresh_store(const std::string& name) {
  const auto db_path = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "dryrun" / (name + ".sqlite");
  std::filesystem::create_directories(db_path.parent_path());
  std::filesystem::remove(db_path);
  return store::Store::open(db_path);
}

// The short plan with `repetitions` run on `rig` through the real drivers over its ptys, by the
// simulated operator; `prompts` gets how many prompts it answered.
run::RunOutcome run_short_plan(rig::SimulatedRig& rig, store::Store& db, int repetitions, int* prompts) {
  auto amp = daq::open_transport(rig.profile().amplifier.link.port, daq::serial_settings(rig.profile().amplifier.link));
  auto drive = daq::open_transport(rig.profile().drive.link.port, daq::serial_settings(rig.profile().drive.link));
  AutoOperator op(rig, testing::test_prompt_s);
  const auto plan = run::parse_plan(testing::short_plan_toml(repetitions), "short.toml");
  const auto outcome = run::execute_plan(plan, rig.profile(), *amp, *drive, db, op);
  if (prompts) *prompts = op.prompts_seen();
  return outcome;
}

}  // namespace

TEST_CASE("a dry run of a short plan completes and its reduction returns the plant's input") {
  const auto profile =
      profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
  rig::SimulatedRigOptions options;
  options.time_scale = 50;
  options.seed = 7;
  rig::SimulatedRig rig(profile, options);
  auto db = fresh_store("short");
  int prompts = 0;
  const auto outcome = run_short_plan(rig, db, 2, &prompts);
  INFO(outcome.reason);
  REQUIRE(outcome.status == store::ExitStatus::success);
  CHECK(outcome.gaps == 0);
  CHECK(prompts > 0);
  CHECK_FALSE(rig.drive().state().controller_enable);  // inhibited at the end

  // Every stream holds every row, and the rows are the amplifier's samples in order.
  const auto streams = db.streams(outcome.run);
  for (const auto& s : streams) CHECK(s.sample_count == static_cast<std::int64_t>(outcome.rows));
  auto log = store::export_forcelog(db, outcome.run);
  REQUIRE(log.rows() == outcome.rows);
  for (std::size_t i = 1; i < log.rows(); ++i) REQUIRE(log.t_s[i] - log.t_s[i - 1] == Approx(0.02));

  // Each repetition is a fill of its own (plant::FillScatter): the input is the mean of the two
  // fills' steady states, and the two fills differ.
  const auto fills = rig.fills();
  REQUIRE(fills.size() == 2);
  CHECK(fills[0].number == 1);
  CHECK(fills[1].number == 2);
  CHECK(plant::static_friction(fills[0].powder) != plant::static_friction(fills[1].powder));
  const auto reduced = reduction::reduce_log(log, profile);
  REQUIRE(reduced.points.size() == 2);
  for (const auto& p : reduced.points) {
    const auto t1 = plant::steady_truth(profile, fills[0].powder, options.seal, p.setpoint_rpm);
    const auto t2 = plant::steady_truth(profile, fills[1].powder, options.seal, p.setpoint_rpm);
    INFO("setpoint " << p.setpoint_rpm);
    CHECK(p.tau_Pa.n == 2);
    CHECK(p.sigma_Pa.mean == Approx((t1.sigma_Pa + t2.sigma_Pa) / 2).epsilon(0.003));
    CHECK(p.tau_Pa.mean == Approx((t1.tau_Pa + t2.tau_Pa) / 2).epsilon(0.005));
    CHECK(p.ratio.mean == Approx((t1.ratio + t2.ratio) / 2).epsilon(0.005));
    // The SD of two repetitions is |r1 - r2| / sqrt(2): the fills' difference, not the noise's.
    CHECK(p.ratio.sd == Approx(std::abs(t1.ratio - t2.ratio) / std::sqrt(2.0)).epsilon(0.25).margin(0.0005));
  }
}

TEST_CASE("a dry run at 300 times real time completes, its drive watchdog held to what the drive's code holds") {
  // The 1 s watchdog in simulated seconds would be 300 s = 300000 ms, beyond the monitoring-time
  // code's VD range (±214748.3647): the drive refused it and the run failed before it started.
  const auto profile =
      profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
  REQUIRE(profile.drive.watchdog_s == Approx(1.0));
  rig::SimulatedRigOptions options;
  options.time_scale = 300;
  rig::SimulatedRig rig(profile, options);
  CHECK(rig.profile().drive.watchdog_s == Approx(214.748));
  auto db = fresh_store("speedup-300");
  const auto outcome = run_short_plan(rig, db, 1, nullptr);
  INFO(outcome.reason);
  CHECK(outcome.status == store::ExitStatus::success);
  CHECK_FALSE(rig.drive().state().controller_enable);
}
