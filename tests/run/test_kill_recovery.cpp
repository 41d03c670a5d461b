// Reliability: kill -9 of `rheo dryrun` (and of `rheo acquire`) mid-run. The store must open, every block committed
// before the kill must be intact (all streams the same length, readable end to end), and the run
// must be marked aborted on the next open.
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "profile/rig_profile.hpp"
#include "rig/simulated_rig.hpp"
#include "store/forcelog_io.hpp"
#include "store/store.hpp"

using namespace rheo;

TEST_CASE("kill -9 mid-run loses nothing committed and the run is marked aborted on the next open") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "kill9";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto db_path = dir / "run.sqlite";
  const std::string rheo = std::string(RHEO_BINARY_DIR) + "/app/rheo";
  const std::string plan = std::string(RHEO_SOURCE_DIR) + "/plans/semolina-12-speeds.toml";

  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const std::string log = (dir / "dryrun.log").string();
    std::freopen(log.c_str(), "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    ::execl(rheo.c_str(), rheo.c_str(), "dryrun", "--plan", plan.c_str(), "--db", db_path.c_str(), "--report",
            (dir / "report").c_str(), "--speedup", "20", static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  // Wait until the run has a few seconds of rig time in the store, then kill without warning.
  std::int64_t rows_before_kill = 0;
  for (int i = 0; i < 300 && rows_before_kill < 1500; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!std::filesystem::exists(db_path)) continue;
    try {
      auto db = store::Store::open(db_path, {.sync_full = true, .must_exist = true});
      const auto runs = db.list_runs();
      if (!runs.empty()) rows_before_kill = runs.front().sample_count;
    } catch (const std::exception&) {
      // the schema may not be there yet
    }
  }
  REQUIRE(rows_before_kill >= 1500);
  REQUIRE(::kill(child, SIGKILL) == 0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  CHECK(WIFSIGNALED(status));

  auto db = store::Store::open(db_path, {.sync_full = true, .must_exist = true});
  const auto aborted = db.mark_unfinished_runs_aborted();
  REQUIRE(aborted.size() == 1);
  const auto stop = db.run_stop(aborted.front());
  REQUIRE(stop);
  CHECK(stop->exit_status == store::ExitStatus::aborted);
  const auto streams = db.streams(aborted.front());
  REQUIRE(streams.size() >= 8);
  for (const auto& s : streams) CHECK(s.sample_count == streams.front().sample_count);
  CHECK(streams.front().sample_count >= rows_before_kill);
  const auto log = store::export_forcelog(db, aborted.front());
  CHECK(static_cast<std::int64_t>(log.rows()) == streams.front().sample_count);
  for (std::size_t i = 1; i < log.rows(); ++i) REQUIRE(log.t_s[i] > log.t_s[i - 1]);
}

namespace {
std::string replace_line(std::string text, const std::string& line, const std::string& by) {
  const auto at = text.find(line);
  REQUIRE(at != std::string::npos);
  return text.replace(at, line.size(), by);
}
}  // namespace

// The same kill on the real-rig path: `rheo acquire` in a child process talks to a simulated rig
// in this process over its ptys (as to the hardware), so when the child dies without a word the
// drive must stop by itself: its communication monitoring trips CE0 and inhibits the pulses.
TEST_CASE("kill -9 of rheo acquire mid-run: the drive's communication monitoring inhibits it") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "kill9-acquire";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto base = profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
  rig::SimulatedRigOptions options;
  options.time_scale = 20;
  rig::SimulatedRig rig(base, options);

  // The rig's profile with the simulators' ptys as its ports (what a lab edits for its own rig).
  std::string text = base.toml_text;
  text = replace_line(text, "port = \"/dev/ttyS0\"", "port = \"" + rig.profile().amplifier.link.port + "\"");
  text = replace_line(text, "port = \"/dev/ttyS1\"", "port = \"" + rig.profile().drive.link.port + "\"");
  text = replace_line(text, "watchdog_s = 1.0", fmt::format("watchdog_s = {}", rig.profile().drive.watchdog_s));
  const auto profile_path = dir / "rig-on-ptys.toml";
  std::ofstream(profile_path) << text;
  const auto plan_path = dir / "plan.toml";
  std::ofstream(plan_path) << "[plan]\nmaterial = \"semolina\"\n[bed]\nheight_mm = 3.0\n[speeds]\nrpm = [100, 200]\n"
                              "min_dwell_s = 20\nrecord_s = 20\n[tare]\nmode = \"automatic\"\nrecord_s = 10\n"
                              "[repetitions]\ncount = 1\n";
  const auto db_path = dir / "run.sqlite";
  const std::string rheo = std::string(RHEO_BINARY_DIR) + "/app/rheo";

  int to_child[2];
  REQUIRE(::pipe(to_child) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    ::dup2(to_child[0], STDIN_FILENO);
    ::close(to_child[1]);
    std::freopen((dir / "acquire.log").c_str(), "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    ::execl(rheo.c_str(), rheo.c_str(), "acquire", "--profile", profile_path.c_str(), "--plan", plan_path.c_str(),
            "--db", db_path.c_str(), "--report", (dir / "report").c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  ::close(to_child[0]);
  // The operator confirms every prompt (the bed is set; the positioner lifts the plate).
  const std::string enters(8, '\n');
  REQUIRE(::write(to_child[1], enters.data(), enters.size()) == static_cast<ssize_t>(enters.size()));

  // Wait until the cell turns at the first speed, then kill without warning.
  bool turning = false;
  for (int i = 0; i < 300 && !turning; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto s = rig.drive().state();
    turning = s.running && s.controller_enable && s.cell_rpm > 50;
  }
  REQUIRE(turning);
  REQUIRE(rig.drive().state().monitoring);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  REQUIRE(::kill(child, SIGKILL) == 0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  CHECK(WIFSIGNALED(status));
  ::close(to_child[1]);

  // One second of silence (the profile's watchdog) trips it; allow for the ramp down.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto after = rig.drive().state();
  CHECK(after.tripped);
  CHECK(after.fault_name == "CE0");
  CHECK_FALSE(after.running);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  CHECK(rig.drive().state().cell_rpm == Approx(0).margin(0.5));

  // And the store: the committed blocks are there, the run is aborted on the next open.
  auto db = store::Store::open(db_path, {.must_exist = true});
  const auto aborted = db.mark_unfinished_runs_aborted();
  REQUIRE(aborted.size() == 1);
  const auto streams = db.streams(aborted.front());
  REQUIRE_FALSE(streams.empty());
  for (const auto& s : streams) CHECK(s.sample_count == streams.front().sample_count);
  CHECK(streams.front().sample_count > 0);
}
