// The run engine when it reads the amplifier late (a loaded host, a slow commit): an in-test
// amplifier whose blocks lag seconds of samples behind the device's clock, and whose F_n is set by
// the drive's speed at each sample's own acquisition. What the engine promises: every row is filed
// under the setpoint and phase that held when it was measured (no work row carries the previous
// speed's force), its phase events sit on the first row of their phase, and every sample up to the
// end of the plan is stored, once, in order.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <utility>

#include "forcelog/columns.hpp"
#include "profile/rig_profile.hpp"
#include "run/engine.hpp"
#include "short_plan.hpp"
#include "store/forcelog_io.hpp"

using namespace rheo;

namespace {

constexpr std::size_t rows_per_read = 25;  // half a second at 50 Hz: few commits, a fast test

// The bed's forces as a function of the cell's speed at the moment of measurement: a step with
// every setpoint, so that a row filed under the wrong speed shows.
double Fn_at(double rpm) { return 100.0 + 0.5 * rpm; }
double Ft_at(double rpm) { return 40.0 + 0.1 * rpm; }

// Holds any setpoint at once (so that the drive reports the setpoint while the old rows are still
// unread: the case that misled the engine).
class InstantDrive final : public daq::Drive {
 public:
  void enable() override {}
  void set_cell_speed_rpm(double rpm) override { rpm_ = rpm; }
  double frequency_for_cell_rpm(double rpm) const override { return rpm / 10; }
  daq::DrivePoll poll() override { return {rpm_, rpm_ / 10, true, std::nullopt}; }
  void keep_alive() override {}
  daq::DriveStopOutcome stop() override { return ++stops, daq::DriveStopOutcome{true, false, ""}; }
  daq::DriveStopOutcome inhibit_now() noexcept override { return ++inhibits, daq::DriveStopOutcome{true, false, ""}; }
  std::optional<std::string> stop_requested() const override { return std::nullopt; }

  double rpm() const { return rpm_; }
  int stops = 0, inhibits = 0;

 private:
  double rpm_ = 0;
};

// The device measures `rows_per_read` samples between two reads (its clock is the read count), at
// the drive's speed of that moment; the reader is `lag_rows` behind from the start and stays so.
// Each block says how many rows are still waiting, as the SPIDER8's MSV? count does.
class LateAmplifier final : public daq::Amplifier {
 public:
  LateAmplifier(const profile::RigProfile& rig, const InstantDrive& drive, std::size_t lag_rows)
      : rate_hz_(rig.amplifier.sample_rate_hz),
        drive_(drive),
        lag_rows_(lag_rows),
        channels_{rig.normal_force.amplifier_channel, rig.tangential_force.amplifier_channel,
                  rig.bed_height.amplifier_channel} {}
  std::string start_session() override { return "late amplifier"; }
  void configure() override {}
  void start() override { measure(lag_rows_); }
  daq::AmplifierBlock read() override {
    measure(rows_per_read);
    daq::AmplifierBlock b;
    b.first_sample = next_;
    b.rate_hz = rate_hz_;
    b.channels = channels_;
    b.rows = rows_per_read;
    for (std::size_t r = 0; r < rows_per_read; ++r) {
      const double rpm = rpm_at[next_ + r];
      b.physical.insert(b.physical.end(), {Fn_at(rpm), Ft_at(rpm), 3.0});
      b.raw.insert(b.raw.end(),
                   {static_cast<std::int32_t>(10 * Fn_at(rpm)), static_cast<std::int32_t>(10 * Ft_at(rpm)), 30});
    }
    next_ += rows_per_read;
    b.backlog_rows = rpm_at.size() - next_;
    b.counted_at = std::chrono::steady_clock::now();
    return b;
  }
  void stop() override {}
  void while_waiting(std::function<void()>) override {}

  std::vector<double> rpm_at;  // the cell's speed at each sample the device measured

 private:
  void measure(std::size_t rows) { rpm_at.insert(rpm_at.end(), rows, drive_.rpm()); }

  double rate_hz_;
  const InstantDrive& drive_;
  std::size_t lag_rows_;
  std::vector<int> channels_;
  std::uint64_t next_ = 0;
};

class QuickOperator final : public run::Operator {
 public:
  bool prompt_done(const run::Step&, double elapsed_s, double) override { return elapsed_s >= 1.0; }
};

}  // namespace

TEST_CASE("engine reading late: rows are filed by their acquisition time, none lost") {
  const double lag_s = GENERATE(6.0, 20.0);  // less and more than the plan's min_dwell_s (12 s)
  INFO("lag " << lag_s << " s");
  const auto rig = profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
  const auto plan = run::parse_plan(testing::short_plan_toml(2), "short.toml");
  const auto path = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "engine-backlog" /
                    ("lag-" + std::to_string(static_cast<int>(lag_s)) + ".sqlite");
  std::filesystem::create_directories(path.parent_path());
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  auto db = store::Store::open(path);

  InstantDrive drive;
  const auto lag_rows = static_cast<std::size_t>(lag_s * rig.amplifier.sample_rate_hz);
  LateAmplifier amp(rig, drive, lag_rows);
  QuickOperator op;
  const auto outcome = run::execute_plan(plan, rig, amp, drive, db, op);
  INFO(outcome.reason);
  REQUIRE(outcome.status == store::ExitStatus::success);
  CHECK(drive.stops == 1);
  CHECK(drive.inhibits == 0);

  const auto log = store::export_forcelog(db, outcome.run);
  const double rate = rig.amplifier.sample_rate_hz;
  // Complete: every sample read is stored once, in order, and the reading went on past the last
  // sample measured while the plan still held a speed (the backlog at the end is not dropped).
  REQUIRE(log.rows() == outcome.rows);
  for (std::size_t i = 0; i < log.rows(); ++i) REQUIRE(log.t_s[i] == Approx(static_cast<double>(i) / rate));
  std::size_t last_moving = 0;
  for (std::size_t i = 0; i < amp.rpm_at.size(); ++i)
    if (amp.rpm_at[i] != 0) last_moving = i;
  CHECK(log.rows() > last_moving);

  // Right: a row of a work or tare phase was measured at its setpoint, and carries that speed's forces.
  std::map<std::pair<int, double>, std::size_t> held_rows;  // (rep, setpoint) -> rows of work/tare
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < log.rows(); ++i) {
    if (log.phase[i] == forcelog::Phase::idle) continue;
    ++held_rows[{log.rep[i], log.setpoint_rpm[i]}];
    if (amp.rpm_at[i] != log.setpoint_rpm[i] || log.Fn_N[i] != Fn_at(log.setpoint_rpm[i]) ||
        log.Ft_N[i] != Ft_at(log.setpoint_rpm[i])) {
      if (wrong++ < 3)
        UNSCOPED_INFO("row " << i << " (" << forcelog::to_string(log.phase[i]) << ", " << log.setpoint_rpm[i]
                             << " rpm) was measured at " << amp.rpm_at[i] << " rpm, F_n " << log.Fn_N[i] << " N");
    }
  }
  CHECK(wrong == 0);

  // Each visit (work and tare at each speed, both repetitions) holds at least min_dwell + record
  // of its own rows (the tare's record is no longer than the work's here): the dwell was counted
  // on them, not on the backlog read meanwhile.
  const double least_rows = (run::effective_min_dwell_s(plan, rig) + plan.record_s) * rate;
  CHECK(held_rows.size() == 4);  // 2 speeds x 2 repetitions (work and tare share a setpoint)
  for (const auto& [visit, rows] : held_rows) {
    INFO("rep " << visit.first << ", " << visit.second << " rpm");
    CHECK(static_cast<double>(rows) >= 2 * least_rows);  // work + tare
  }

  // Events sit on the row of the sample at which they happened: each phase event on the first row
  // of its phase.
  std::size_t phases = 0, steadies = 0;
  for (const auto& e : db.events(outcome.run)) {
    if (e.kind == "steady") ++steadies;
    if (e.kind != "phase") continue;
    ++phases;
    const auto row = static_cast<std::size_t>(e.sample_index);
    REQUIRE(row > 0);
    REQUIRE(row < log.rows());
    CHECK(log.phase[row] != forcelog::Phase::idle);
    CHECK(log.phase[row - 1] == forcelog::Phase::idle);
  }
  CHECK(phases == 8);  // work and tare per speed per repetition
  CHECK(steadies == phases);
}
