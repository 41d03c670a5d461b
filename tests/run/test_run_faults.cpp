// Reliability of a live run against the simulated rig: the amplifier link lost mid-run (continue
// or stop as the plan says), a full disk, and a drive trip. Each ends with the simulated drive
// inhibited, the stored streams consistent, and a message that says what happened.
#include <catch2/catch.hpp>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "rig/simulated_rig.hpp"
#include "run/auto_operator.hpp"
#include "run/engine.hpp"
#include "short_plan.hpp"
#include "store/forcelog_io.hpp"

using namespace rheo;
using Catch::Matchers::Contains;

namespace {

using run::AutoOperator;

// Injects a fault once, when the run has been working at a speed for `after_s` of amplifier time.
class FaultDuringWork final : public run::RunObserver {
 public:
  FaultDuringWork(double after_s, std::function<void()> fault) : after_s_(after_s), fault_(std::move(fault)) {}
  void on_status(const run::EngineStatus& s) override {
    if (fired || s.phase != run::StatusPhase::work) return;
    if (!work_started_s_) work_started_s_ = s.t_s;
    if (s.t_s - *work_started_s_ >= after_s_) {
      fired = true;
      fired_at_s = s.t_s;
      fault_();
    }
  }
  bool fired = false;
  double fired_at_s = 0;

 private:
  double after_s_;
  std::function<void()> fault_;
  std::optional<double> work_started_s_;
};

std::string plan_text(const std::string& faults_table = "") { return testing::short_plan_toml(1, faults_table); }

struct Bench {
  explicit Bench(const std::string& name, store::OpenOptions store_options = {})
      : profile(profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml")),
        rig(profile,
            [] {
              rig::SimulatedRigOptions o;
              o.time_scale = 50;
              o.seed = 3;
              return o;
            }()),
        db_path(prepare(name)),
        db(store::Store::open(db_path, store_options)),
        amp(daq::open_transport(rig.profile().amplifier.link.port, daq::serial_settings(rig.profile().amplifier.link))),
        drive(daq::open_transport(rig.profile().drive.link.port, daq::serial_settings(rig.profile().drive.link))),
        op(rig, testing::test_prompt_s) {}

  static std::filesystem::path prepare(const std::string& name) {
    const auto path = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "run-faults" / (name + ".sqlite");
    std::filesystem::create_directories(path.parent_path());
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
    return path;
  }

  run::RunOutcome run(const std::string& plan, run::RunObserver* observer) {
    run::EngineOptions options;
    options.device_clock_scale = rig.options().time_scale;
    return run::execute_plan(run::parse_plan(plan, "faults.toml"), rig.profile(), *amp, *drive, db, op, observer,
                             options);
  }

  std::vector<std::string> event_kinds(store::RunId run) const {
    std::vector<std::string> kinds;
    for (const auto& e : db.events(run)) kinds.push_back(e.kind);
    return kinds;
  }
  bool has_event(store::RunId run, const std::string& kind) const {
    const auto kinds = event_kinds(run);
    return std::find(kinds.begin(), kinds.end(), kind) != kinds.end();
  }

  // Every stream holds the same committed rows, and the rows read back end to end.
  void check_streams_consistent(store::RunId run, std::uint64_t rows) const {
    const auto streams = db.streams(run);
    REQUIRE(streams.size() >= 8);
    for (const auto& s : streams) CHECK(s.sample_count == static_cast<std::int64_t>(rows));
    const auto log = store::export_forcelog(db, run);
    CHECK(log.rows() == rows);
    for (std::size_t i = 1; i < log.rows(); ++i) REQUIRE(log.t_s[i] > log.t_s[i - 1]);
  }

  profile::RigProfile profile;
  rig::SimulatedRig rig;
  std::filesystem::path db_path;
  store::Store db;
  std::unique_ptr<daq::Transport> amp, drive;
  AutoOperator op;
};

}  // namespace

TEST_CASE("amplifier link lost mid-run: reconnect, record the gap, continue, the drive stays fed") {
  Bench bench("link-lost-continue");
  // 1.5 s of a dead cable with a power cycle: longer than the drive's 1 s watchdog, and the
  // device comes back reset, so its samples in between are lost.
  FaultDuringWork fault(4.0,
                        [&] { bench.rig.amplifier().faults().disconnect_for(std::chrono::milliseconds(1500), true); });
  const auto outcome = bench.run(plan_text(), &fault);
  INFO(outcome.reason);
  REQUIRE(fault.fired);
  REQUIRE(outcome.status == store::ExitStatus::success);
  CHECK(outcome.gaps >= 1);
  CHECK(bench.has_event(outcome.run, "amplifier_link_lost"));
  CHECK(bench.has_event(outcome.run, "amplifier_gap"));
  CHECK(bench.has_event(outcome.run, "amplifier_link_restored"));
  const auto state = bench.rig.drive().state();
  CHECK_FALSE(state.tripped);  // fed while the amplifier was away: no CE0
  CHECK_FALSE(state.controller_enable);
  bench.check_streams_consistent(outcome.run, outcome.rows);

  // The gap is on the sample clock: the rows jump by the lost samples, and the event says how many.
  const auto log = store::export_forcelog(bench.db, outcome.run);
  double largest_step_s = 0;
  for (std::size_t i = 1; i < log.rows(); ++i) largest_step_s = std::max(largest_step_s, log.t_s[i] - log.t_s[i - 1]);
  CHECK(largest_step_s > 1.0);  // 1.5 s wall at 50x is far more than a second of amplifier time
  const auto events = bench.db.events(outcome.run);
  const auto gap = std::find_if(events.begin(), events.end(), [](const auto& e) { return e.kind == "amplifier_gap"; });
  REQUIRE(gap != events.end());
  const auto lost = nlohmann::json::parse(gap->payload_json).at("lost_samples").get<double>();
  CHECK(largest_step_s == Approx((lost + 1) / 50.0));
}

TEST_CASE("amplifier link lost mid-run with [faults] amplifier_link_lost = stop: stop, drive inhibited") {
  Bench bench("link-lost-stop");
  FaultDuringWork fault(4.0,
                        [&] { bench.rig.amplifier().faults().disconnect_for(std::chrono::milliseconds(1500), true); });
  const auto outcome = bench.run(plan_text("[faults]\namplifier_link_lost = \"stop\"\n"), &fault);
  REQUIRE(fault.fired);
  CHECK(outcome.status == store::ExitStatus::failed);
  CHECK_THAT(outcome.reason, Contains("amplifier link was lost") && Contains("amplifier_link_lost = \"stop\""));
  CHECK(bench.has_event(outcome.run, "amplifier_link_lost"));
  CHECK(bench.has_event(outcome.run, "drive_inhibited"));
  CHECK_FALSE(bench.rig.drive().state().controller_enable);
  CHECK_FALSE(bench.rig.drive().state().running);
  bench.check_streams_consistent(outcome.run, outcome.rows);
  const auto stop = bench.db.run_stop(outcome.run);
  REQUIRE(stop);
  CHECK(stop->exit_status == store::ExitStatus::failed);
}

TEST_CASE("the disk fills up mid-run: drive inhibited, clean stop, clear message, nothing committed lost") {
  // The store may grow to 192 KiB: the schema and the start record fit, the run's blocks do not.
  Bench bench("disk-full", {.max_size_bytes = 192 * 1024});
  const auto outcome = bench.run(plan_text(), nullptr);
  INFO(outcome.reason);
  CHECK(outcome.status == store::ExitStatus::failed);
  CHECK_THAT(outcome.reason,
             Contains("disk holding the store is full") && Contains("committed before this one is intact"));
  CHECK(outcome.rows > 500);  // it did record for a while
  CHECK_FALSE(bench.rig.drive().state().controller_enable);
  CHECK_FALSE(bench.rig.drive().state().running);

  // Opened again without the limit (space freed): every committed block is there, the run is
  // closed (its stop record, or aborted on this open when even that did not fit).
  auto db = store::Store::open(bench.db_path, {.must_exist = true});
  db.mark_unfinished_runs_aborted();
  const auto stop = db.run_stop(outcome.run);
  REQUIRE(stop);
  CHECK(stop->exit_status != store::ExitStatus::success);
  const auto streams = db.streams(outcome.run);
  for (const auto& s : streams) CHECK(s.sample_count == static_cast<std::int64_t>(outcome.rows));
  const auto log = store::export_forcelog(db, outcome.run);
  CHECK(log.rows() == outcome.rows);
}

TEST_CASE("a drive trip mid-run: stop, record the fault, say what it means, drive inhibited") {
  Bench bench("drive-trip");
  FaultDuringWork fault(4.0, [&] { bench.rig.drive().trip("OC5"); });
  const auto outcome = bench.run(plan_text(), &fault);
  REQUIRE(fault.fired);
  CHECK(outcome.status == store::ExitStatus::failed);
  CHECK_THAT(outcome.reason, Contains("the drive tripped") && Contains("Ixt overload") && Contains("reset the trip"));
  const auto events = bench.db.events(outcome.run);
  const auto fault_event =
      std::find_if(events.begin(), events.end(), [](const auto& e) { return e.kind == "drive_fault"; });
  REQUIRE(fault_event != events.end());
  CHECK_THAT(fault_event->payload_json, Contains("\"fault\":15"));
  CHECK(bench.has_event(outcome.run, "drive_inhibited"));
  const auto state = bench.rig.drive().state();
  CHECK_FALSE(state.controller_enable);
  CHECK_FALSE(state.running);
  CHECK(state.tripped);  // the program never resets a trip itself
  bench.check_streams_consistent(outcome.run, outcome.rows);
}
