// The Lenze driver against the simulated drive: one suite, run over a pty and through the
// fault-injecting loopback; then the loopback's faults (corruption, silence, a cut link).
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <thread>

#include "daq/lenze/safety.hpp"
#include "lenze_rig.hpp"

using namespace lenze_test;

TEST_CASE("driver suite over a pty and through the loopback", "[lenze][driver]") {
  LinkKind kind = GENERATE(LinkKind::pty, LinkKind::loopback);
  INFO("link: " << name(kind));

  SECTION("read and write any code") {
    Bench b(kind, sim_options(true));
    Driver d(*b.host, driver_options(true));
    d.write({11}, Value::decimal(55.5));
    CHECK(d.read({11}).number() == Approx(55.5));
    CHECK(b.drive.state().telegrams == 2);
    CHECK(d.read({200}).text == "82EV rheo simulator");
    CHECK_THROWS_AS(d.read({999}), NoSuchCode);
    CHECK_THROWS_AS(d.read({1002, 0, true}), NoSuchCode);
    CHECK_THROWS_WITH(d.write({46}, Value::decimal(100)), Catch::Contains("NAK") && Catch::Contains("C0046"));
    CHECK_THROWS_AS(d.write({50}, Value::decimal(1)), Refused);  // read-only
    CHECK(d.repeats() == 4);                                     // each NAK was repeated twice
  }

  SECTION("ramps, enable, speed and normal stop") {
    Bench b(kind, sim_options(true));
    Driver d(*b.host, driver_options(true));
    d.set_ramps(0.2, 0.2);
    CHECK(d.read_number("accel_time") == Approx(0.2));
    DriveSafety guard(d);
    guard.enable();
    d.set_cell_speed_rpm(60);
    CHECK(d.read_number("frequency_setpoint") == Approx(10.0));  // 2 * 60 * 5 / 60
    sleep_s(0.4);
    CHECK(d.output_frequency_hz() == Approx(10.0).margin(1e-3));  // no load: no compensation
    StatusWord s = d.status();
    CHECK(s.controller_state == 6);
    CHECK(s.at_setpoint);
    InhibitOutcome out = guard.stop();
    CHECK(out.acknowledged);
    CHECK_FALSE(guard.armed());
    CHECK_FALSE(b.drive.state().controller_enable);
    CHECK(d.output_frequency_hz() == 0);
  }

  SECTION("speed under load holds within 0.5 % with slip compensation") {
    SimulatorOptions o = sim_options(true);
    o.motor.slip_factor = 1.02;  // a warm rotor: the nameplate compensation leaves 2 % of the slip
    Bench b(kind, o);
    b.drive.set_load(std::make_shared<ConstantLoad>(cell_torque_for(0.8)));
    Driver d(*b.host, driver_options(true));
    DriveSafety guard(d);
    guard.enable();
    d.set_cell_speed_rpm(100);
    sleep_s(0.5);
    double true_rpm = b.drive.state().cell_rpm;
    SpeedReading r = d.read_speed();
    // Residual 0.02 * 90 * 0.8 = 1.44 motor rpm of 500: -0.29 %.
    CHECK(std::abs(true_rpm - 100) / 100 < 0.005);
    CHECK(true_rpm == Approx(100 - 1.44 / 5).margin(0.02));
    CHECK(r.slip_known);
    CHECK(r.torque_fraction == Approx(0.8).margin(0.01));
    CHECK(std::abs(r.cell_rpm - true_rpm) / 100 < 0.005);
    CHECK(guard.stop().acknowledged);
  }

  SECTION("without compensation the speed error is reported, not hidden") {
    Bench b(kind, sim_options(false));
    b.drive.set_load(std::make_shared<ConstantLoad>(cell_torque_for(0.8)));
    Driver d(*b.host, driver_options(false));
    DriveSafety guard(d);
    guard.enable();
    d.set_cell_speed_rpm(100);
    sleep_s(0.5);
    double true_error_pct = (b.drive.state().cell_rpm - 100) / 100 * 100;
    SpeedReading r = d.read_speed();
    CHECK(true_error_pct == Approx(-14.4).margin(0.05));  // slip 72 motor rpm of 500
    CHECK(r.error_pct == Approx(true_error_pct).margin(0.5));
    CHECK(r.output_frequency_hz == Approx(16.6667).margin(1e-3));  // 60 f / p alone would say 100 rpm
    CHECK(guard.stop().acknowledged);
  }

  SECTION("host slip correction brings the speed back within 0.5 %") {
    Bench b(kind, sim_options(false));
    b.drive.set_load(std::make_shared<ConstantLoad>(cell_torque_for(0.8)));
    DriverConfig o = driver_options(false);
    o.host_slip_correction = true;
    Driver d(*b.host, o);
    DriveSafety guard(d);
    guard.enable();
    d.set_cell_speed_rpm(100);
    for (int i = 0; i < 4; ++i) {
      sleep_s(0.2);
      d.update_speed();
    }
    sleep_s(0.2);
    CHECK(std::abs(b.drive.state().cell_rpm - 100) / 100 < 0.005);
    CHECK(guard.stop().acknowledged);
  }

  SECTION("status word, current fault, history and TRIP reset") {
    Bench b(kind, sim_options(true));
    Driver d(*b.host, driver_options(true));
    CHECK(d.current_fault() == 0);
    b.drive.trip("OC5");
    StatusWord s = d.status();
    CHECK(s.controller_state == 8);
    CHECK_FALSE(s.ready);
    CHECK(d.current_fault() == 15);
    CHECK(d.describe_fault(15) == "OC5 (drive Ixt overload)");
    CHECK(d.fault_history() == std::array<int, 3>{15, 0, 0});
    DriveSafety guard(d);
    CHECK_THROWS_AS(guard.enable(), DriveTripped);  // never starts a tripped drive
    CHECK_FALSE(b.drive.state().controller_enable);
    d.reset_trip();
    CHECK(d.status().controller_state == 3);
    CHECK(d.current_fault() == 0);
  }

  SECTION("communication monitoring on and off") {
    Bench b(kind, sim_options(true));
    Driver d(*b.host, driver_options(true));
    d.set_comm_monitoring(true);
    CHECK(b.drive.state().monitoring);
    d.set_comm_monitoring(false);
    CHECK_FALSE(b.drive.state().monitoring);
  }
}

TEST_CASE("driver repeats through corruption and silence on the loopback", "[lenze][driver]") {
  Bench b(LinkKind::loopback, sim_options(true));
  Driver d(*b.host, driver_options(true));
  d.write({46}, Value::decimal(12.5));

  SECTION("corrupted bytes both ways") {
    rheo::daq::LinkFaults faults;
    faults.corrupt_probability = 0.01;
    b.loop->set_faults(rheo::daq::Direction::host_to_device, faults);
    b.loop->set_faults(rheo::daq::Direction::device_to_host, faults);
    int good = 0;
    for (int i = 0; i < 100; ++i) {
      try {
        if (d.read({46}).number() == 12.5) ++good;
      } catch (const NoReply&) {
      }
    }
    CHECK(good >= 98);  // 3 tries at ~10 % telegram loss each
    CHECK(d.repeats() > 0);
    CHECK(b.loop->counters(rheo::daq::Direction::device_to_host).corrupted > 0);
  }

  SECTION("two timeouts, then the reply") {
    b.loop->force_timeouts(rheo::daq::End::host, 2);
    CHECK(d.read({46}).number() == 12.5);
    CHECK(d.repeats() == 2);
  }

  SECTION("a '?' reply is repeated") {
    b.drive.inject_parity_errors(1);
    CHECK(d.read({46}).number() == 12.5);
    CHECK(d.repeats() == 1);
    CHECK(b.drive.state().check_errors == 1);
  }

  SECTION("two threads never have two requests outstanding") {
    std::atomic<int> good{0};
    auto poll = [&](int code, double expected) {
      for (int i = 0; i < 100; ++i)
        if (d.read({code}).number() == expected) ++good;
    };
    d.write({11}, Value::decimal(44));
    std::thread other(poll, 11, 44.0);
    poll(46, 12.5);
    other.join();
    CHECK(good == 200);
    CHECK(d.repeats() == 0);
  }

  SECTION("a cut link ends in NoReply after the bounded tries") {
    b.loop->disconnect();
    auto t0 = std::chrono::steady_clock::now();
    CHECK_THROWS_AS(d.read({46}), NoReply);
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2));
  }
}
