// The run engine against in-test devices (daq::Amplifier, daq::Drive): no pty, no simulator, no
// clock but the fake amplifier's sample count. What the engine promises on its own: an amplifier
// that fails mid-run leaves the drive inhibited (never stopped normally) with every block before
// the failure committed; a drive trip does the same; a plan that completes stops the drive
// normally and records one steady event per dwell.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <stdexcept>

#include "profile/rig_profile.hpp"
#include "reduction/steady_state.hpp"
#include "run/engine.hpp"
#include "short_plan.hpp"
#include "store/forcelog_io.hpp"

using namespace rheo;
using Catch::Matchers::Contains;

namespace {

constexpr std::size_t rows_per_block = 10;

// Blocks of constant readings at the profile's rate (F_n at Fn_N, drifting by Fn_drift_N_per_s);
// throws on read number `fail_at_read` (1-based).
class FakeAmplifier final : public daq::Amplifier {
 public:
  FakeAmplifier(const profile::RigProfile& rig, std::size_t fail_at_read, double Fn_N = 100.0,
                double Fn_drift_N_per_s = 0.0)
      : rate_hz_(rig.amplifier.sample_rate_hz),
        channels_{rig.normal_force.amplifier_channel, rig.tangential_force.amplifier_channel,
                  rig.bed_height.amplifier_channel},
        fail_at_read_(fail_at_read),
        Fn_N_(Fn_N),
        Fn_drift_N_per_s_(Fn_drift_N_per_s) {}
  std::string start_session() override { return "fake amplifier"; }
  void configure() override {}
  void start() override { started = true; }
  daq::AmplifierBlock read() override {
    if (++reads == fail_at_read_) throw std::runtime_error("the fake amplifier's cable was cut");
    daq::AmplifierBlock b;
    b.first_sample = next_sample_;
    b.rate_hz = rate_hz_;
    b.channels = channels_;
    b.rows = rows_per_block;
    for (std::size_t r = 0; r < rows_per_block; ++r) {
      // Fn, Ft, δ in channel order; raw digits alike, so that the raw streams can be checked too.
      const double t_s = static_cast<double>(next_sample_ + r) / rate_hz_;
      b.physical.insert(b.physical.end(), {Fn_N_ + Fn_drift_N_per_s_ * t_s, 40.0, 3.0});
      b.raw.insert(b.raw.end(), {1000, 400, 30});
    }
    if (reads == 1) b.incidents.push_back({daq::AmplifierIncident::Kind::warning, "filter moved", 0, 0});
    next_sample_ += rows_per_block;
    return b;
  }
  void stop() override { stopped = true; }
  void while_waiting(std::function<void()> hook) override { hook_ = std::move(hook); }

  std::size_t reads = 0;
  bool started = false, stopped = false;

 private:
  double rate_hz_;
  std::vector<int> channels_;
  std::size_t fail_at_read_;
  double Fn_N_, Fn_drift_N_per_s_;
  std::uint64_t next_sample_ = 0;
  std::function<void()> hook_;
};

// Holds any setpoint at once; trips on poll number `trip_at_poll` (0 = never).
class FakeDrive final : public daq::Drive {
 public:
  explicit FakeDrive(std::size_t trip_at_poll = 0) : trip_at_poll_(trip_at_poll) {}
  void enable() override { ++enables; }
  void set_cell_speed_rpm(double rpm) override { setpoint_rpm = rpm, setpoints.push_back(rpm); }
  double frequency_for_cell_rpm(double rpm) const override { return rpm / 10; }
  daq::DrivePoll poll() override {
    ++polls;
    daq::DrivePoll p{setpoint_rpm, setpoint_rpm / 10, true, std::nullopt};
    if (polls == trip_at_poll_) p.fault = daq::DriveFault{11, "OC1 (short circuit)"};
    return p;
  }
  void keep_alive() override {}
  daq::DriveStopOutcome stop() override { return ++stops, daq::DriveStopOutcome{true, false, ""}; }
  daq::DriveStopOutcome inhibit_now() noexcept override { return ++inhibits, daq::DriveStopOutcome{true, false, ""}; }
  std::optional<std::string> stop_requested() const override { return std::nullopt; }

  int enables = 0, stops = 0, inhibits = 0;
  std::size_t polls = 0;
  double setpoint_rpm = 0;
  std::vector<double> setpoints;

 private:
  std::size_t trip_at_poll_;
};

// The last status the engine published, as the live display would show it.
class LastStatus final : public run::RunObserver {
 public:
  void on_status(const run::EngineStatus& s) override { last = s; }
  run::EngineStatus last;
};

class QuickOperator final : public run::Operator {
 public:
  bool prompt_done(const run::Step&, double elapsed_s, double) override { return elapsed_s >= 1.0; }
};

struct Bench {
  explicit Bench(const std::string& name)
      : rig(profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml")),
        plan(run::parse_plan(testing::short_plan_toml(1), "short.toml")) {
    const auto path = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "engine-fakes" / (name + ".sqlite");
    std::filesystem::create_directories(path.parent_path());
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
    db.emplace(store::Store::open(path));
  }
  run::RunOutcome run(daq::Amplifier& amp, daq::Drive& drive, run::RunObserver* observer = nullptr) {
    QuickOperator op;
    return run::execute_plan(plan, rig, amp, drive, *db, op, observer);
  }
  std::vector<std::string> event_kinds(store::RunId run) const {
    std::vector<std::string> kinds;
    for (const auto& e : db->events(run)) kinds.push_back(e.kind);
    return kinds;
  }
  profile::RigProfile rig;
  run::Plan plan;
  std::optional<store::Store> db;
};

}  // namespace

TEST_CASE(
    "engine on fakes: an amplifier that fails mid-run leaves the drive inhibited and every earlier block stored") {
  Bench bench("amplifier-fails");
  const std::size_t fail_at = 200;  // well into the first dwell (the prompts take a few blocks)
  FakeAmplifier amp(bench.rig, fail_at);
  FakeDrive drive;
  LastStatus display;
  const auto outcome = bench.run(amp, drive, &display);
  CHECK(outcome.status == store::ExitStatus::failed);
  CHECK_THAT(outcome.reason, Contains("cable was cut"));
  // The display's last word is the stop and its reason, not the dwell it was in.
  CHECK(display.last.phase == run::StatusPhase::stopped);
  CHECK_THAT(display.last.message, Contains("cable was cut"));
  CHECK(drive.enables == 1);
  CHECK(drive.inhibits == 1);
  CHECK(drive.stops == 0);
  // Every block before the failing read, and nothing else.
  CHECK(outcome.rows == (fail_at - 1) * rows_per_block);
  const auto log = store::export_forcelog(*bench.db, outcome.run);
  REQUIRE(log.rows() == (fail_at - 1) * rows_per_block);
  CHECK(log.t_s.back() == Approx(static_cast<double>(log.rows() - 1) / bench.rig.amplifier.sample_rate_hz));
  CHECK(log.Fn_N.back() == 100.0);
  CHECK(log.Ft_N.back() == 40.0);
  const auto kinds = bench.event_kinds(outcome.run);
  REQUIRE(!kinds.empty());
  CHECK(kinds.back() == "drive_inhibited");
  CHECK(std::count(kinds.begin(), kinds.end(), "amplifier_warning") == 1);
  const auto stop = bench.db->run_stop(outcome.run);
  REQUIRE(stop);
  CHECK(stop->exit_status == store::ExitStatus::failed);
}

TEST_CASE("engine on fakes: a drive trip stops the run with the drive inhibited and the fault recorded") {
  Bench bench("drive-trips");
  FakeAmplifier amp(bench.rig, 0);
  FakeDrive drive(150);
  const auto outcome = bench.run(amp, drive);
  CHECK(outcome.status == store::ExitStatus::failed);
  CHECK_THAT(outcome.reason, Contains("OC1"));
  CHECK(drive.inhibits == 1);
  CHECK(drive.stops == 0);
  // The block read before the trip's poll is committed: 150 reads, 150 blocks.
  CHECK(amp.reads == 150);
  CHECK(outcome.rows == 150 * rows_per_block);
  const auto kinds = bench.event_kinds(outcome.run);
  CHECK(std::count(kinds.begin(), kinds.end(), "drive_fault") == 1);
  CHECK(kinds.back() == "drive_inhibited");
}

TEST_CASE("engine on fakes: a plan that completes stops the drive normally, one steady event per dwell") {
  Bench bench("completes");
  FakeAmplifier amp(bench.rig, 0);
  FakeDrive drive;
  const auto outcome = bench.run(amp, drive);
  INFO(outcome.reason);
  REQUIRE(outcome.status == store::ExitStatus::success);
  CHECK(drive.stops == 1);
  CHECK(drive.inhibits == 0);
  CHECK(amp.started);
  CHECK(amp.stopped);
  std::size_t dwells = 0;
  std::vector<double> dwell_setpoints;
  for (const auto& s : run::expand_plan(bench.plan))
    if (s.kind == run::StepKind::dwell) ++dwells, dwell_setpoints.push_back(s.setpoint_rpm);
  const auto kinds = bench.event_kinds(outcome.run);
  CHECK(static_cast<std::size_t>(std::count(kinds.begin(), kinds.end(), "steady")) == dwells);
  CHECK(static_cast<std::size_t>(std::count(kinds.begin(), kinds.end(), "phase")) == dwells);
  CHECK(kinds.back() == "drive_stopped");
  // Every dwell's setpoint was written, in plan order, and the drive was left at zero.
  std::vector<double> nonzero;
  for (double rpm : drive.setpoints)
    if (rpm != 0) nonzero.push_back(rpm);
  CHECK(nonzero == dwell_setpoints);
  CHECK(drive.setpoints.back() == 0);
  CHECK(outcome.rows == amp.reads * rows_per_block);
}

TEST_CASE("engine on fakes: a live run waits for a drift the reduction would pass only at its limit") {
  // F_n of 1 N drifting by 90 % of the profile's max_drift_N (0.05 N) per window: the profile's own
  // criterion (what the reduction applies to the stored rows) calls it steady, the live run's,
  // tightened to 80 %, does not, so every dwell runs to max_dwell_s and says not steady. At 70 %
  // both agree and every dwell is steady.
  Bench bench("live-margin");
  const auto& s = bench.rig.steady_state;
  REQUIRE(s.max_drift_N == Approx(0.05));
  const double window_s = s.window_s;
  std::vector<double> t, fn, ft;
  for (int k = 0; k < static_cast<int>(window_s * bench.rig.amplifier.sample_rate_hz); ++k) {
    t.push_back(k / bench.rig.amplifier.sample_rate_hz);
    fn.push_back(1.0 + 0.9 * s.max_drift_N / window_s * t.back());
    ft.push_back(40.0);
  }
  const auto offline = reduction::trailing_window_unsteady(t, {fn, ft}, {"Fn_N", "Ft_N"}, s);
  CHECK_FALSE(offline.has_value());
  const auto count = [&](const std::vector<std::string>& kinds, const char* kind) {
    return static_cast<std::size_t>(std::count(kinds.begin(), kinds.end(), kind));
  };
  std::size_t dwells = 0;
  for (const auto& step : run::expand_plan(bench.plan)) dwells += step.kind == run::StepKind::dwell;
  {
    FakeAmplifier amp(bench.rig, 0, 1.0, 0.9 * s.max_drift_N / window_s);
    FakeDrive drive;
    const auto outcome = bench.run(amp, drive);
    const auto kinds = bench.event_kinds(outcome.run);
    CHECK(count(kinds, "steady") == 0);
    CHECK(count(kinds, "not_steady") == dwells);
  }
  {
    FakeAmplifier amp(bench.rig, 0, 1.0, 0.7 * s.max_drift_N / window_s);
    FakeDrive drive;
    const auto outcome = bench.run(amp, drive);
    const auto kinds = bench.event_kinds(outcome.run);
    CHECK(count(kinds, "steady") == dwells);
    CHECK(count(kinds, "not_steady") == 0);
  }
}
