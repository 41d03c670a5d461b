// `rheo lenze status|read|write|set-speed`: the Lenze 8200 vector over LECOM-A/B.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>

#include "app/commands.hpp"
#include "daq/lenze/driver.hpp"
#include "daq/lenze/safety.hpp"
#include "daq/transport/transport.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::app {
namespace {

using namespace rheo::daq::lenze;

struct LenzeArgs {
  std::string port;
  std::optional<int> address;
  std::string profile = "opalinski-2016";
  std::string code;
  std::string value;
  double rpm = 0;
  double hold_s = 5;
  bool host_slip = false;
};

struct Connection {
  profile::RigProfile rig;
  std::unique_ptr<daq::Transport> link;
  std::unique_ptr<Driver> driver;
};

Connection connect(const LenzeArgs& a) {
  Connection c;
  c.rig = profile::resolve_profile(a.profile);
  DriverConfig o = DriverConfig::from_profile(c.rig.drive);
  if (a.address) o.address = *a.address;
  o.host_slip_correction = a.host_slip;
  c.link = daq::open_transport(a.port, daq::serial_settings(c.rig.drive.link));
  c.driver = std::make_unique<Driver>(*c.link, o, CodeTable::for_drive(c.rig.drive, c.rig.source_path));
  return c;
}

std::string value_text(const Value& v) { return encode_value(v); }

void run_status(const LenzeArgs& a) {
  Connection c = connect(a);
  Driver& d = *c.driver;
  std::printf("drive %02d on %s\n", d.options().address, c.link->describe().c_str());
  std::printf("output frequency: %.2f Hz (C0050)\n", d.output_frequency_hz());
  std::printf("motor current:    %.2f A (C0054)\n", d.motor_current_A());
  StatusWord s = d.status();
  std::printf("status word:      H%04X = %s\n", s.raw, d.table().describe(s).c_str());
  std::printf("current fault:    %s\n", d.describe_fault(d.current_fault()).c_str());
  auto history = d.fault_history();
  std::printf("fault history:    %s, %s, %s\n", d.table().fault_name(history[0]).c_str(),
              d.table().fault_name(history[1]).c_str(), d.table().fault_name(history[2]).c_str());
}

std::string code_title(const Driver& d, const CodeRef& code) {
  const TableEntry* e = code.subcode == 0 ? d.table().find_code(code.code) : nullptr;
  return e ? fmt::format("{} {}", code_label(code), e->key) : code_label(code);
}

void run_read(const LenzeArgs& a) {
  Connection c = connect(a);
  CodeRef code = parse_code_label(a.code);
  Value v = c.driver->read(code);
  const TableEntry* e = code.subcode == 0 ? c.driver->table().find_code(code.code) : nullptr;
  std::string unit = e && !e->unit.empty() ? " " + e->unit : "";
  std::printf("%s = %s%s\n", code_title(*c.driver, code).c_str(), value_text(v).c_str(), unit.c_str());
}

void run_write(const LenzeArgs& a) {
  Connection c = connect(a);
  CodeRef code = parse_code_label(a.code);
  Value v;
  try {
    v = decode_value(a.value);
  } catch (const ProtocolError& e) {
    throw std::invalid_argument(fmt::format("--value: {}", e.what()));
  }
  c.driver->write(code, v);
  std::printf("%s = %s: ACK\n", code_title(*c.driver, code).c_str(), value_text(v).c_str());
}

void print_reading(double t_s, const SpeedReading& r) {
  std::printf("t=%5.1f s  f=%6.2f Hz  I=%5.2f A  speed %7.2f rpm (estimate)  error %+6.2f %%\n", t_s,
              r.output_frequency_hz, r.current_A, r.cell_rpm, r.error_pct);
  std::fflush(stdout);
}

void run_set_speed(const LenzeArgs& a) {
  Connection c = connect(a);
  Driver& d = *c.driver;
  if (a.rpm < c.rig.speed.min_rpm || a.rpm > c.rig.speed.max_rpm)
    throw std::invalid_argument(
        fmt::format("--rpm {}: expected {}-{} rpm (profile [speed])", a.rpm, c.rig.speed.min_rpm, c.rig.speed.max_rpm));
  DriveSafety::install_signal_handlers();
  DriveSafety guard(d);
  try {
    guard.enable();
    d.set_cell_speed_rpm(a.rpm);
    std::printf("enabled drive %02d: %.2f rpm at the cell = %.3f Hz (p = %d, i = %g, slip %s)\n", d.options().address,
                a.rpm, d.frequency_for_cell_rpm(a.rpm), d.options().pole_pairs, d.options().gear_ratio,
                d.options().drive_compensates_slip ? "compensated by the drive (C0021)"
                : d.options().host_slip_correction ? "corrected by the host from the current"
                                                   : "not compensated");
    std::fflush(stdout);
    auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    double last_print = -1;
    SpeedReading r;
    double sum_rpm = 0, sum_error = 0;
    int steady_samples = 0;
    while (elapsed() < a.hold_s) {
      if (!DriveSafety::wait_or_stop(std::chrono::milliseconds(200))) break;
      StatusWord s = d.status();
      if (s.controller_state == d.table().value("state_trip"))
        throw DriveTripped(fmt::format("drive tripped while running: {}", d.describe_fault(d.current_fault())));
      r = d.update_speed();
      if (elapsed() > a.hold_s - 1.0) {  // the last second: the reported steady value
        sum_rpm += r.cell_rpm;
        sum_error += r.error_pct;
        ++steady_samples;
      }
      if (elapsed() - last_print >= 1.0) {
        print_reading(elapsed(), r);
        last_print = elapsed();
      }
    }
    if (DriveSafety::stop_requested()) {
      InhibitOutcome out = guard.inhibit_now();
      throw std::runtime_error(
          fmt::format("stopped by signal {}; drive {}", DriveSafety::stop_signal(),
                      out.acknowledged ? "inhibited (C0040 = 0 ACKed)" : "not answering: C0040 = 0 broadcast"));
    }
    if (steady_samples > 0) {
      std::printf(
          "actual speed: %.2f rpm at the cell, setpoint %.2f rpm, error %+.2f %% (estimated from C0050 and C0054: "
          "60 f / p minus the slip the current implies; no encoder)\n",
          sum_rpm / steady_samples, a.rpm, sum_error / steady_samples);
    }
    InhibitOutcome out = guard.stop();
    std::printf("%s\n", out.acknowledged ? "drive inhibited (C0040 = 0 ACKed)"
                                         : "drive did not ACK C0040 = 0: broadcast sent to 00");
  } catch (...) {
    if (guard.armed()) {
      InhibitOutcome out = guard.inhibit_now();
      std::fprintf(stderr, "rheo: drive %s\n",
                   out.acknowledged ? "inhibited (C0040 = 0 ACKed)"
                                    : fmt::format("did not ACK C0040 = 0 ({}); broadcast {}", out.problem,
                                                  out.broadcast_sent ? "sent" : "failed too")
                                          .c_str());
    }
    throw;
  }
}

void add_link_options(CLI::App* cmd, LenzeArgs& a) {
  cmd->add_option("--port", a.port, "serial device, pty path, or tcp:HOST:PORT")->required();
  cmd->add_option("--address", a.address, "drive address C0009 (default: the profile's)")->check(CLI::Range(1, 99));
  cmd->add_option("--profile", a.profile, "rig profile file or id")->capture_default_str();
}

}  // namespace

void add_lenze_commands(CLI::App& rheo) {
  auto args = std::make_shared<LenzeArgs>();
  CLI::App* lenze = rheo.add_subcommand("lenze", "Lenze 8200 vector inverter over LECOM-A/B");
  lenze->require_subcommand(1);

  CLI::App* status = lenze->add_subcommand("status", "output frequency, status word decoded, current fault");
  add_link_options(status, *args);
  status->callback([args] { run_status(*args); });

  CLI::App* read = lenze->add_subcommand("read", "read any code");
  add_link_options(read, *args);
  read->add_option("--code", args->code, "C0050, 50, C1002/3 or !03EA03")->required();
  read->callback([args] { run_read(*args); });

  CLI::App* write = lenze->add_subcommand("write", "write any code");
  add_link_options(write, *args);
  write->add_option("--code", args->code, "C0011, 11, C1002/3")->required();
  write->add_option("--value", args->value, "VD (100, -2.5) or VH (H0200)")->required();
  write->callback([args] { run_write(*args); });

  CLI::App* set_speed = lenze->add_subcommand("set-speed", "enable, run at --rpm for --hold s, report, inhibit");
  add_link_options(set_speed, *args);
  set_speed->add_option("--rpm", args->rpm, "cell speed, rpm")->required();
  set_speed->add_option("--hold", args->hold_s, "seconds at speed")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  set_speed->add_flag("--host-slip", args->host_slip, "without drive slip compensation: add the host's slip estimate");
  set_speed->callback([args] { run_set_speed(*args); });
}

}  // namespace rheo::app
