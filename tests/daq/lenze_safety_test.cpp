// Every exit path of a program that enabled the drive ends with the simulated drive inhibited:
// normal end, error, exception, lost link (broadcast fallback, and the drive's own CE0 when even
// that cannot get through), host silence with monitoring on. The signal and kill -9 paths run the
// real binary: lenze_cli_test.cpp; std::exit and std::terminate a child process running the engine:
// tests/run/test_exit_hooks.cpp.
#include <catch2/catch.hpp>
#include <stdexcept>

#include "daq/lenze/safety.hpp"
#include "lenze_rig.hpp"

using namespace lenze_test;

namespace {
void run_until_turning(Driver& d, DriveSafety& guard, Bench& b) {
  guard.enable();
  d.set_cell_speed_rpm(60);
  sleep_s(0.2);
  REQUIRE(b.drive.state().running);
  REQUIRE(guard.armed());
}
}  // namespace

TEST_CASE("safety: normal end inhibits and switches monitoring off", "[lenze][safety]") {
  Bench b(LinkKind::loopback, sim_options(true));
  DriverConfig o = driver_options(true);
  o.watchdog_s = 0.4;
  Driver d(*b.host, o);
  {
    DriveSafety guard(d);
    run_until_turning(d, guard, b);
    CHECK(b.drive.state().monitoring);
    CHECK(guard.stop().acknowledged);
  }
  SimulatedDriveState s = b.drive.state();
  CHECK_FALSE(s.controller_enable);
  CHECK_FALSE(s.running);
  CHECK_FALSE(s.monitoring);
  sleep_s(0.6);  // longer than the watchdog: an idle drive must not trip CE0 after a normal end
  CHECK_FALSE(b.drive.state().tripped);
}

TEST_CASE("safety: an exception unwinds through the guard", "[lenze][safety]") {
  Bench b(LinkKind::loopback, sim_options(true));
  Driver d(*b.host, driver_options(true));
  try {
    DriveSafety guard(d);
    run_until_turning(d, guard, b);
    throw std::runtime_error("plan step failed");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) == "plan step failed");
  }
  CHECK_FALSE(b.drive.state().controller_enable);
  CHECK_FALSE(b.drive.state().running);
}

TEST_CASE("safety: a drive error (TRIP while running) leaves C0040 = 0", "[lenze][safety]") {
  Bench b(LinkKind::loopback, sim_options(true));
  Driver d(*b.host, driver_options(true));
  try {
    DriveSafety guard(d);
    run_until_turning(d, guard, b);
    b.drive.trip("OC5");
    if (d.status().controller_state == d.table().value("state_trip")) throw DriveTripped("tripped while running");
    FAIL("the trip was not seen");
  } catch (const DriveTripped&) {
  }
  SimulatedDriveState s = b.drive.state();
  CHECK_FALSE(s.controller_enable);  // so a later TRIP reset does not restart the motor
  CHECK(s.tripped);
  CHECK_FALSE(s.running);
}

TEST_CASE("safety: when the addressed drive does not answer, C0040 = 0 is broadcast", "[lenze][safety]") {
  Bench b(LinkKind::loopback, sim_options(true));
  Driver d(*b.host, driver_options(true));
  InhibitOutcome out;
  {
    DriveSafety guard(d);
    run_until_turning(d, guard, b);
    // The three tries of C0040 = 0 (9 bytes each) reach the line with their address '01' turned
    // into '11': drive 01 stays silent, as it does for another drive's telegram.
    for (std::uint64_t n : {1, 10, 19}) b.loop->corrupt_byte(rheo::daq::Direction::host_to_device, n);
    out = guard.inhibit_now();
    CHECK(guard.armed());  // not acknowledged: the destructor tries again
  }
  CHECK_FALSE(out.acknowledged);
  CHECK(out.broadcast_sent);
  CHECK_THAT(out.problem, Catch::Contains("no complete reply"));
  sleep_s(0.05);
  SimulatedDriveState s = b.drive.state();
  CHECK(s.broadcasts >= 1);
  CHECK_FALSE(s.controller_enable);
  CHECK_FALSE(s.running);
}

TEST_CASE("safety: a cut link leaves the stop to the drive's monitoring (CE0)", "[lenze][safety]") {
  Bench b(LinkKind::loopback, sim_options(true));
  DriverConfig o = driver_options(true);
  o.watchdog_s = 0.4;
  Driver d(*b.host, o);
  InhibitOutcome out;
  {
    DriveSafety guard(d);
    run_until_turning(d, guard, b);
    b.loop->disconnect();
    out = guard.inhibit_now();
  }
  CHECK_FALSE(out.acknowledged);
  CHECK_FALSE(out.broadcast_sent);
  sleep_s(0.6);
  SimulatedDriveState s = b.drive.state();
  CHECK(s.tripped);
  CHECK(s.fault_name == "CE0");
  CHECK_FALSE(s.running);
}

TEST_CASE("safety: a host that falls silent (crash) is stopped by CE0", "[lenze][safety]") {
  Bench b(LinkKind::loopback, sim_options(true));
  DriverConfig o = driver_options(true);
  o.watchdog_s = 0.4;
  Driver d(*b.host, o);
  DriveSafety guard(d);
  run_until_turning(d, guard, b);
  sleep_s(0.6);  // the host does nothing at all, as if it had died
  SimulatedDriveState s = b.drive.state();
  CHECK(s.tripped);
  CHECK(s.fault_name == "CE0");
  CHECK_FALSE(s.running);
  CHECK(d.current_fault() == 61);
}

TEST_CASE("safety: a stop request wakes the wait at once", "[lenze][safety]") {
  CHECK_FALSE(DriveSafety::stop_requested());
  DriveSafety::install_signal_handlers();
  std::raise(SIGTERM);
  CHECK(DriveSafety::stop_requested());
  CHECK(DriveSafety::stop_signal() == SIGTERM);
  auto t0 = std::chrono::steady_clock::now();
  CHECK_FALSE(DriveSafety::wait_or_stop(std::chrono::seconds(5)));
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(100));
}
