#include "daq/lenze/driver.hpp"

#include <fmt/format.h>

#include <cmath>

namespace rheo::daq::lenze {

DriverConfig DriverConfig::from_profile(const profile::Drive& drive) {
  DriverConfig o;
  o.address = drive.address;
  o.reply_timeout = std::chrono::milliseconds(static_cast<long>(std::ceil(drive.comm_timeout_ms)));
  o.retries = drive.retries;
  o.pole_pairs = drive.motor_pole_pairs;
  o.gear_ratio = drive.gear_ratio;
  o.rated_slip_rpm = drive.rated_slip_rpm;
  o.max_frequency_hz = drive.max_frequency_hz;
  o.accel_time_s = drive.accel_time_s;
  o.decel_time_s = drive.decel_time_s;
  o.drive_compensates_slip = drive.slip_compensation;
  o.watchdog_s = drive.watchdog_s;
  return o;
}

Driver::Driver(Transport& link, DriverConfig options, CodeTable table)
    : link_(link), options_(options), table_(std::move(table)) {
  check_address(options_.address);
  if (is_group_address(options_.address))
    throw ProtocolError(fmt::format(
        "drive address {:02d} is a group address; a drive has 01-99 without multiples of 10", options_.address));
}

std::unique_lock<std::timed_mutex> Driver::take_line() {
  std::unique_lock lock(line_, std::defer_lock);
  auto budget = options_.reply_timeout * (options_.retries + 1) + std::chrono::milliseconds(100);
  if (!lock.try_lock_for(budget))
    throw NoReply(fmt::format("drive {:02d}: the line stayed busy for {} ms", options_.address, budget.count()));
  return lock;
}

Reply Driver::transact(const Bytes& request, const CodeRef& code, bool is_read) {
  auto line = take_line();
  std::string last_problem = "no reply";
  bool nak = false;
  std::array<std::uint8_t, 64> buffer{};
  for (unsigned attempt = 0; attempt <= options_.retries; ++attempt) {
    if (attempt > 0) ++repeats_;
    try {
      link_.discard_input();
      link_.write(request);
      decoder_.reset();
      auto deadline = std::chrono::steady_clock::now() + options_.reply_timeout;
      ReplyDecoder::Status status = ReplyDecoder::Status::incomplete;
      while (status == ReplyDecoder::Status::incomplete) {
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) break;
        std::size_t n = link_.read_some(buffer, left);
        if (n > 0) status = decoder_.feed(std::span(buffer.data(), n));
      }
      if (status == ReplyDecoder::Status::incomplete) {
        last_problem = fmt::format("no complete reply within {} ms", options_.reply_timeout.count());
        continue;
      }
      if (status == ReplyDecoder::Status::malformed) {
        last_problem = decoder_.error();
        continue;
      }
    } catch (const LinkError& e) {
      last_problem = e.what();
      try {
        link_.reopen();
      } catch (const LinkError& again) {
        last_problem += fmt::format("; reopen failed: {}", again.what());
      }
      continue;
    }
    const Reply& reply = decoder_.reply();
    if (is_read) {
      if (reply.kind == ReplyKind::value && reply.code.code == code.code && reply.code.subcode == code.subcode)
        return reply;
      if (reply.kind == ReplyKind::unknown_code && reply.code.code == code.code)
        throw NoSuchCode(fmt::format("drive {:02d} has no code {}", options_.address, code_label(code)));
      last_problem = reply.kind == ReplyKind::value
                         ? fmt::format("reply for {} to a read of {}", code_label(reply.code), code_label(code))
                         : fmt::format("reply {}", to_string(reply.kind));
      continue;
    }
    if (reply.kind == ReplyKind::ack) return reply;
    nak = reply.kind == ReplyKind::nak;
    last_problem = fmt::format("reply {}", to_string(reply.kind));
  }
  std::string what = fmt::format("drive {:02d}, {} {}: {} after {} tries", options_.address, is_read ? "read" : "write",
                                 code_label(code), last_problem, options_.retries + 1);
  if (nak)
    throw Refused(what + " (NAK: value out of range, read-only code, or the drive saw a character error every time)");
  throw NoReply(what);
}

Value Driver::read(const CodeRef& code) {
  return transact(encode(ReadRequest{options_.address, code}), code, true).value;
}

void Driver::write(const CodeRef& code, const Value& value) {
  transact(encode(WriteRequest{options_.address, code, value}), code, false);
}

void Driver::broadcast(const CodeRef& code, const Value& value, int group_address) {
  if (!is_group_address(group_address))
    throw ProtocolError(fmt::format("address {:02d} is not a group address (00, 10 ... 90)", group_address));
  auto line = take_line();
  link_.discard_input();
  link_.write(encode(WriteRequest{group_address, code, value}));
}

double Driver::read_number(std::string_view key) { return read(table_.code(key)).number(); }

void Driver::write_number(std::string_view key, double value) {
  const TableEntry& e = table_.entry(key);
  Value v = e.format == Value::Format::hex ? Value::hex_word(static_cast<std::uint16_t>(value)) : Value::decimal(value);
  write(table_.code(key), v);
}

double Driver::frequency_for_cell_rpm(double cell_rpm) const {
  return options_.pole_pairs * cell_rpm * options_.gear_ratio / 60.0;  // n_s = 60 f / p, n_motor = i n_cell
}

void Driver::set_cell_speed_rpm(double cell_rpm) {
  double f = frequency_for_cell_rpm(cell_rpm) + (options_.host_slip_correction ? slip_correction_hz_ : 0.0);
  if (std::abs(f) > options_.max_frequency_hz)
    throw DriveError(fmt::format("{} rpm at the cell needs {:.2f} Hz, above the maximum frequency C0011 = {} Hz",
                                 cell_rpm, f, options_.max_frequency_hz));
  write(table_.code("frequency_setpoint"), Value::decimal(f));
  setpoint_rpm_ = cell_rpm;
}

SpeedReading Driver::read_speed() {
  SpeedReading r;
  r.setpoint_rpm = setpoint_rpm_;
  r.output_frequency_hz = output_frequency_hz();
  r.current_A = motor_current_A();
  if (rated_current_A_ < 0) {
    try {
      rated_current_A_ = read_number("motor_rated_current");
    } catch (const DriveError&) {
      rated_current_A_ = 0;
    }
  }
  double sync_rpm = 60.0 * std::abs(r.output_frequency_hz) / options_.pole_pairs;
  if (rated_current_A_ > 0 && r.current_A > 0) {
    // Torque from current: I^2 = I0^2 + I_q^2, I_q proportional to torque (I0 = magnetising
    // current, an assumption in the code table); slip linear in torque (physics-catalogue C11).
    double i0 = table_.value("motor_no_load_current_pct") / 100.0 * rated_current_A_;
    double denominator = rated_current_A_ * rated_current_A_ - i0 * i0;
    if (denominator > 0) {
      r.torque_fraction = std::sqrt(std::max(0.0, r.current_A * r.current_A - i0 * i0) / denominator);
      r.slip_rpm = options_.rated_slip_rpm * r.torque_fraction;
      r.slip_known = true;
    }
  }
  r.cell_rpm = std::max(0.0, sync_rpm - r.slip_rpm) / options_.gear_ratio;  // n_out = (60 f / p - slip) / i
  if (r.setpoint_rpm != 0) r.error_pct = (r.cell_rpm - r.setpoint_rpm) / r.setpoint_rpm * 100.0;
  return r;
}

SpeedReading Driver::update_speed() {
  SpeedReading r = read_speed();
  if (options_.host_slip_correction && !options_.drive_compensates_slip && r.slip_known && setpoint_rpm_ != 0) {
    double wanted = options_.pole_pairs * r.slip_rpm / 60.0;
    if (std::abs(wanted - slip_correction_hz_) > 0.005) {
      slip_correction_hz_ = wanted;
      set_cell_speed_rpm(setpoint_rpm_);
    }
  }
  return r;
}

void Driver::enable() { write_number("controller_enable", 1); }
void Driver::inhibit() { write_number("controller_enable", 0); }

InhibitOutcome Driver::inhibit_with_fallback() noexcept {
  InhibitOutcome out;
  CodeRef enable{40};
  try {
    enable = table_.code("controller_enable");
    inhibit();
    out.acknowledged = true;
  } catch (const std::exception& e) {
    out.problem = e.what();
  }
  if (!out.acknowledged) {
    int group = options_.address / 10 * 10;
    for (int address : {0, group}) {
      try {
        broadcast(enable, Value::decimal(0), address);
        out.broadcast_sent = true;
      } catch (const std::exception& e) {
        out.problem += fmt::format("; broadcast to {:02d} failed: {}", address, e.what());
      }
      if (group == 0) break;
    }
  }
  return out;
}

double Driver::output_frequency_hz() { return read_number("output_frequency"); }
double Driver::motor_current_A() { return read_number("motor_current"); }

StatusWord Driver::status() {
  Value v = read(table_.code("status_word"));
  return table_.decode_status(static_cast<std::uint16_t>(v.number()));
}

int Driver::current_fault() { return static_cast<int>(read_number("current_fault")); }

std::array<int, 3> Driver::fault_history() {
  return {static_cast<int>(read_number("fault_history_1")), static_cast<int>(read_number("fault_history_2")),
          static_cast<int>(read_number("fault_history_3"))};
}

std::string Driver::describe_fault(int number) const {
  std::string name = table_.fault_name(number);
  std::string meaning = table_.fault_meaning(number);
  if (number == table_.value("fault_noEr") || meaning.empty()) return name;
  return fmt::format("{} ({})", name, meaning);
}

void Driver::reset_trip() {
  write_number("trip_reset", table_.value("trip_reset_value"));
  StatusWord s = status();
  if (s.controller_state == table_.value("state_trip")) {
    int fault = current_fault();
    throw DriveTripped(
        fmt::format("drive {:02d} is still tripped after TRIP reset: {}", options_.address, describe_fault(fault)));
  }
}

void Driver::set_ramps(double accel_s, double decel_s) {
  write_number("accel_time", accel_s);
  write_number("decel_time", decel_s);
}

void Driver::set_comm_monitoring(bool on) {
  if (on && table_.has_code("comm_monitoring_time") && options_.watchdog_s > 0)
    write_number("comm_monitoring_time", options_.watchdog_s * 1000.0);
  write_number("comm_monitoring", table_.value(on ? "comm_monitoring_trip" : "comm_monitoring_off"));
}

}  // namespace rheo::daq::lenze
