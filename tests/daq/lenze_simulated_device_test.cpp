// The motor model (ramps, slip, current) with hand-computed values, the code table, and the
// simulated drive's replies and faults, byte for byte, in simulated time.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>

#include "daq/lenze/codes.hpp"
#include "daq/lenze/motor_model.hpp"
#include "daq/lenze/simulated_device.hpp"

using namespace rheo::daq::lenze;

namespace {
// 4-pole motor, 90 rpm rated slip at 1.7 N m, i = 5, eta_G = 0.9 (the default profile's motor).
MotorParameters rig_motor() {
  MotorParameters m;
  m.pole_pairs = 2;
  m.rated_slip_rpm = 90;
  m.rated_torque_Nm = 1.7;
  m.rated_current_A = 1.5;
  m.no_load_current_A = 0.9;
  m.gear_ratio = 5;
  m.gear_efficiency = 0.9;
  return m;
}

// Cell torque that loads the motor to `fraction` of its rated torque.
double cell_torque_for(double fraction) { return fraction * 1.7 * 5 * 0.9; }

void run(MotorModel& m, double seconds, double setpoint_hz, bool running, const DriveSettings& s) {
  for (int i = 0; i < static_cast<int>(seconds / 0.001 + 0.5); ++i) m.step(0.001, setpoint_hz, running, s);
}

struct Bench {
  SimulatedDrive drive;
  double now = 0;
  explicit Bench(SimulatorOptions o = options()) : drive(o, CodeTable{}) {}
  static SimulatorOptions options() {
    SimulatorOptions o;
    o.address = 1;
    o.motor = rig_motor();
    o.settings.max_frequency_hz = 60;
    o.settings.accel_time_s = 2;
    o.settings.decel_time_s = 2;
    o.watchdog_ms = 500;
    return o;
  }
  Bytes send(const Bytes& telegram, double dt = 0.01) {
    now += dt;
    return drive.receive(telegram, now);
  }
  Reply read(int code) {
    Bytes bytes = send(encode(ReadRequest{1, {code}}));
    ReplyDecoder d;
    REQUIRE(d.feed(bytes) == ReplyDecoder::Status::complete);
    return d.reply();
  }
  Bytes write(int code, Value v, int address = 1) { return send(encode(WriteRequest{address, {code}, std::move(v)})); }
  void wait(double seconds) {
    now += seconds;
    drive.advance_to(now);
  }
};
}  // namespace

TEST_CASE("ramp generator: slope is C0011 over C0012 / C0013", "[lenze][motor]") {
  MotorModel m(rig_motor());
  DriveSettings s{60, 2, 4, 0};
  run(m, 0.5, 30, true, s);
  CHECK(m.ramp_frequency_hz() == Approx(15).margin(1e-9));  // 60 Hz / 2 s * 0.5 s
  run(m, 0.6, 30, true, s);
  CHECK(m.ramp_frequency_hz() == Approx(30).margin(1e-9));
  CHECK_FALSE(m.ramping());
  run(m, 1.0, 0, true, s);
  CHECK(m.ramp_frequency_hz() == Approx(15).margin(1e-9));  // 60 Hz / 4 s * 1 s
  run(m, 0.1, 100, true, s);
  run(m, 3.0, 100, true, s);
  CHECK(m.ramp_frequency_hz() == Approx(60));  // clamped at C0011
}

TEST_CASE("slip grows linearly with load torque, current follows torque", "[lenze][motor]") {
  MotorModel m(rig_motor());
  m.set_load(std::make_shared<ConstantLoad>(cell_torque_for(0.5)));
  DriveSettings s{60, 0, 0, 0};
  run(m, 0.01, 25, true, s);
  CHECK(m.motor_torque_Nm() == Approx(0.85));
  // n = 60 f / p - s_N T/T_N = 750 - 45 rpm; cell = 705 / 5.
  CHECK(m.motor_speed_rpm() == Approx(705.0));
  CHECK(m.cell_speed_rpm() == Approx(141.0));
  // I = sqrt(0.9^2 + (sqrt(1.5^2 - 0.9^2) * 0.5)^2) = sqrt(0.81 + 0.36) = 1.0817 A.
  CHECK(m.current_A() == Approx(1.081665).epsilon(1e-5));
  CHECK(m.current_at(0) == Approx(0.9));
  CHECK(m.current_at(1.7) == Approx(1.5));
}

TEST_CASE("slip compensation raises the output frequency so the rotor holds its speed", "[lenze][motor]") {
  MotorModel m(rig_motor());
  m.set_load(std::make_shared<ConstantLoad>(cell_torque_for(0.5)));
  DriveSettings s{60, 0, 0, 100};
  run(m, 0.01, 25, true, s);
  CHECK(m.output_frequency_hz() == Approx(25.0 + 2 * 45.0 / 60.0));  // + p slip / 60
  CHECK(m.motor_speed_rpm() == Approx(750.0));

  MotorParameters warm = rig_motor();
  warm.slip_factor = 1.1;  // rotor slips 10 % more than the nameplate: 4.5 rpm left over
  MotorModel w(warm);
  w.set_load(std::make_shared<ConstantLoad>(cell_torque_for(0.5)));
  run(w, 0.01, 25, true, s);
  CHECK(w.motor_speed_rpm() == Approx(745.5));
}

TEST_CASE("inhibit resets the ramp and the motor coasts down", "[lenze][motor]") {
  MotorModel m(rig_motor());
  DriveSettings s{60, 0, 0, 0};
  run(m, 0.01, 50, true, s);
  CHECK(m.motor_speed_rpm() == Approx(1500));
  run(m, 0.5, 50, false, s);
  CHECK(m.output_frequency_hz() == 0);
  CHECK(m.current_A() == 0);
  CHECK(m.motor_speed_rpm() == Approx(1500 * std::exp(-1.0)).epsilon(1e-3));  // tau = 0.5 s
}

TEST_CASE("code table: defaults, profile overrides, status word round trip", "[lenze][codes]") {
  CodeTable t;
  CHECK(t.code("output_frequency").code == 50);
  CHECK(t.code("status_word").code == 150);
  CHECK(t.entry("status_word").format == Value::Format::hex);
  CHECK_FALSE(t.has_code("comm_monitoring_time"));
  CHECK_THROWS_AS(t.code("comm_monitoring_time"), ProtocolError);

  rheo::profile::Drive d;
  d.codes = {{"output_frequency", 51}, {"status_bit_ready", 14}, {"fault_CE0", 62}};
  CodeTable o = CodeTable::for_drive(d, "lab.toml");
  CHECK(o.code("output_frequency").code == 51);
  CHECK(o.entry("output_frequency").overridden);
  CHECK(o.fault_name(62) == "CE0");
  CHECK(o.decode_status(0x4000).ready);
  d.codes = {{"ouput_frequency", 51}};
  CHECK_THROWS_WITH(CodeTable::for_drive(d, "lab.toml"),
                    Catch::Contains("lab.toml") && Catch::Contains("drive.codes.ouput_frequency"));

  StatusWord s = t.decode_status(0x8600);
  CHECK(s.ready);
  CHECK(s.controller_state == 6);
  CHECK_FALSE(s.pulse_inhibit);
  CHECK(t.encode_status(s) == 0x8600);
  CHECK(t.describe(s) == "ready, controller enabled, pulses on, CW, state 6 (operation enabled)");
  ControlWord c;
  c.inhibit = true;
  c.trip_reset = true;
  CHECK(t.encode_control(c) == 0x0A00);
  CHECK(t.fault_name(61) == "CE0");
  CHECK(t.fault_name(4242) == "fault 4242");
}

TEST_CASE("simulated drive: enable, setpoint, ramp, read-back", "[lenze][sim]") {
  Bench b;
  CHECK(b.write(46, Value::decimal(25)) == Bytes{ctl::ack});
  CHECK(b.write(40, Value::decimal(1)) == Bytes{ctl::ack});
  b.wait(0.5);
  CHECK(b.read(50).value.number() == Approx(15.3).margin(1e-9));  // 30 Hz/s for 0.51 s
  b.wait(1.0);
  CHECK(b.read(50).value.number() == Approx(25));
  StatusWord s = b.drive.table().decode_status(static_cast<std::uint16_t>(b.read(150).value.hex));
  CHECK(s.controller_state == 6);
  CHECK(s.at_setpoint);
  CHECK(b.read(54).value.number() == Approx(0.9));  // no load: magnetising current
  CHECK(b.read(9).value.number() == 1);
}

TEST_CASE("simulated drive: refuses what a drive refuses", "[lenze][sim]") {
  Bench b;
  CHECK(b.write(46, Value::decimal(61)) == Bytes{ctl::nak});  // above C0011 = 60 Hz
  CHECK(b.write(40, Value::decimal(2)) == Bytes{ctl::nak});   // C0040 is 0 or 1
  CHECK(b.write(50, Value::decimal(10)) == Bytes{ctl::nak});  // read-only
  CHECK(b.write(999, Value::decimal(1)) == Bytes{ctl::nak});  // no such code
  CHECK(b.send(encode(ReadRequest{1, {999}})) == Bytes{0x02, 'D', 'C', 0x04});
  Reply unknown = b.read(999);
  CHECK(unknown.kind == ReplyKind::unknown_code);
  CHECK(unknown.code.code == 999);
  Bytes broken = encode(WriteRequest{1, {40}, Value::decimal(1)});
  broken.back() ^= 0x20;
  CHECK(b.send(broken) == Bytes{ctl::nak});
  CHECK_FALSE(b.drive.state().controller_enable);
  CHECK(b.send(encode(ReadRequest{2, {50}})).empty());  // another drive's address
  CHECK(b.send(encode(ReadRequest{0, {50}})).empty());  // group addresses are never answered
}

TEST_CASE("simulated drive: parity errors give '?' and NAK, then normal replies", "[lenze][sim]") {
  Bench b;
  b.drive.inject_parity_errors(2);
  CHECK(b.send(encode(ReadRequest{1, {46}})) == Bytes{0x02, 0x34, 0x36, 0x3F, 0x03, 0x3E});
  CHECK(b.write(40, Value::decimal(1)) == Bytes{ctl::nak});
  CHECK_FALSE(b.drive.state().controller_enable);
  CHECK(b.read(46).kind == ReplyKind::value);
  CHECK(b.drive.state().check_errors == 1);
}

TEST_CASE("simulated drive: broadcast C40 = 0 inhibits without a reply", "[lenze][sim]") {
  Bench b;
  b.write(46, Value::decimal(10));
  b.write(40, Value::decimal(1));
  b.wait(0.5);
  REQUIRE(b.drive.state().running);
  CHECK(b.write(40, Value::decimal(0), 0).empty());
  CHECK_FALSE(b.drive.state().controller_enable);
  CHECK_FALSE(b.drive.state().running);
  CHECK(b.drive.state().broadcasts == 1);
}

TEST_CASE("simulated drive: CE0 when the host falls silent with monitoring on", "[lenze][sim]") {
  Bench b;
  b.write(126, Value::decimal(1));
  b.write(46, Value::decimal(10));
  b.write(40, Value::decimal(1));
  b.wait(0.4);
  b.read(50);  // keep-alive
  b.wait(0.4);
  CHECK_FALSE(b.drive.state().tripped);
  b.wait(0.2);  // 0.6 s of silence > 500 ms
  SimulatedDriveState s = b.drive.state();
  CHECK(s.tripped);
  CHECK(s.fault_name == "CE0");
  CHECK_FALSE(s.running);
  CHECK(b.read(161).value.number() == 61);
  CHECK(b.read(43).value.number() == 1);
  CHECK(b.drive.table().decode_status(static_cast<std::uint16_t>(b.read(150).value.hex)).controller_state == 8);
  CHECK(b.write(43, Value::decimal(0)) == Bytes{ctl::ack});
  CHECK_FALSE(b.drive.state().tripped);
  CHECK(b.read(162).value.number() == 61);  // history keeps it
}

TEST_CASE("simulated drive: overcurrent TRIP under excessive load", "[lenze][sim]") {
  Bench b;
  b.drive.set_load(std::make_shared<ConstantLoad>(cell_torque_for(2.5)));  // 2.5 T_N: I = 3.5 A > 3 A
  b.write(46, Value::decimal(20));
  b.write(40, Value::decimal(1));
  b.wait(0.2);
  SimulatedDriveState s = b.drive.state();
  CHECK(s.tripped);
  CHECK(s.fault_name == "OC3");  // still on the ramp
  CHECK_FALSE(s.running);
  CHECK(s.controller_enable);  // a TRIP does not clear C0040: the host must
}

TEST_CASE("simulated drive: hardware enable and control-word inhibit override C0040", "[lenze][sim]") {
  Bench b;
  b.write(46, Value::decimal(10));
  b.write(40, Value::decimal(1));
  b.wait(0.1);
  CHECK(b.drive.state().running);
  b.drive.set_hardware_enable(false);
  b.wait(0.01);
  CHECK_FALSE(b.drive.state().running);
  b.drive.set_hardware_enable(true);
  CHECK(b.write(135, Value::hex_word(0x0200)) == Bytes{ctl::ack});
  b.wait(0.01);
  CHECK_FALSE(b.drive.state().running);
  CHECK(b.drive.state().control_word_inhibit);
}
