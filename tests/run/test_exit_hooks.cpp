// The Lenze safety's std::exit and std::terminate hooks (daq/lenze/safety.cpp), through a real
// process: run_exit_child runs the real engine against a simulated rig in this process (over its
// ptys, with the profile's own 7E1 on the drive's) and ends itself mid-run, the cell turning at
// its first speed. Afterwards the simulated drive must be inhibited, not tripped: the child turns
// the drive's communication monitoring off, so CE0 cannot be what stopped it. The control,
// std::_Exit, skips every hook and must leave the drive enabled: it shows the check can fail.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "profile/rig_profile.hpp"
#include "rig/simulated_rig.hpp"

using namespace rheo;

namespace {

struct ChildEnd {
  int status = 0;
  std::string log;
  daq::lenze::SimulatedDriveState drive_at_exit, drive_later;
};

ChildEnd run_child_against_rig(const std::string& how) {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / ("exit-hooks-" + how);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto profile_path = std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml";
  const auto base = profile::load_profile(profile_path);
  REQUIRE(base.drive.link.data_bits == 7);  // the rig's own 7E1 goes over the pty
  rig::SimulatedRigOptions options;
  options.time_scale = 20;
  rig::SimulatedRig rig(base, options);
  const auto plan_path = dir / "plan.toml";
  std::ofstream(plan_path) << "[plan]\nmaterial = \"semolina\"\n[bed]\nheight_mm = 3.0\n[speeds]\nrpm = [100, 200]\n"
                              "min_dwell_s = 20\nrecord_s = 20\n[tare]\nmode = \"automatic\"\nrecord_s = 10\n"
                              "[repetitions]\ncount = 1\n";
  const std::string child_binary = std::string(RHEO_BINARY_DIR) + "/tests/run/run_exit_child";
  REQUIRE(std::filesystem::exists(child_binary));
  const auto log_path = dir / "child.log";

  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::freopen(log_path.c_str(), "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    ::execl(child_binary.c_str(), child_binary.c_str(), profile_path.c_str(), rig.profile().amplifier.link.port.c_str(),
            rig.profile().drive.link.port.c_str(), plan_path.c_str(), (dir / "run.sqlite").c_str(), how.c_str(),
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  ChildEnd end;
  pid_t done = 0;
  for (int i = 0; i < 600 && done == 0; ++i) {  // the first speed is steady after some 30 s of rig time
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    done = ::waitpid(child, &end.status, WNOHANG);
  }
  if (done == 0) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &end.status, 0);
  }
  end.drive_at_exit = rig.drive().state();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // longer than the profile's 1 s watchdog
  end.drive_later = rig.drive().state();
  std::stringstream text;
  text << std::ifstream(log_path).rdbuf();
  end.log = text.str();
  REQUIRE(done == child);
  return end;
}

void check_inhibited_not_tripped(const ChildEnd& end) {
  CHECK_FALSE(end.drive_at_exit.controller_enable);
  CHECK_FALSE(end.drive_later.controller_enable);
  CHECK_FALSE(end.drive_later.running);
  CHECK_FALSE(end.drive_later.tripped);  // the hook inhibited it, not the drive's CE0
  CHECK_FALSE(end.drive_later.monitoring);
  CHECK(end.drive_later.cell_rpm == Approx(0).margin(0.5));
}

}  // namespace

TEST_CASE("run: std::exit mid-run leaves the simulated Lenze drive inhibited (the safety's atexit hook)",
          "[run][lenze][safety]") {
  const ChildEnd end = run_child_against_rig("exit");
  INFO(end.log);
  REQUIRE(WIFEXITED(end.status));
  CHECK(WEXITSTATUS(end.status) == 42);
  CHECK_THAT(end.log, Catch::Contains("steady") && Catch::Contains("now exit"));
  check_inhibited_not_tripped(end);
}

TEST_CASE("run: std::terminate mid-run leaves the simulated Lenze drive inhibited (the safety's terminate hook)",
          "[run][lenze][safety]") {
  const ChildEnd end = run_child_against_rig("terminate");
  INFO(end.log);
  REQUIRE(WIFSIGNALED(end.status));
  CHECK(WTERMSIG(end.status) == SIGABRT);
  CHECK_THAT(end.log, Catch::Contains("now terminate"));
  check_inhibited_not_tripped(end);
}

TEST_CASE("run: control for the lenze exit hooks: std::_Exit runs no hook and leaves the drive enabled",
          "[run][lenze][safety]") {
  const ChildEnd end = run_child_against_rig("_Exit");
  INFO(end.log);
  REQUIRE(WIFEXITED(end.status));
  CHECK(WEXITSTATUS(end.status) == 43);
  CHECK(end.drive_at_exit.controller_enable);
  CHECK(end.drive_later.controller_enable);  // nothing stopped it: monitoring is off in the child
  CHECK(end.drive_later.running);
  CHECK_FALSE(end.drive_later.tripped);
  CHECK(end.drive_later.cell_rpm > 50);
}
