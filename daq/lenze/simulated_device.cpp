#include "daq/lenze/simulated_device.hpp"

#include <fmt/format.h>

#include <cmath>

namespace rheo::daq::lenze {
namespace {
bool is_integer(const Value& v, std::int64_t lo, std::int64_t hi) {
  if (v.format == Value::Format::hex) return v.hex >= lo && v.hex <= hi;
  if (v.format != Value::Format::decimal || v.ten_thousandths % 10000 != 0) return false;
  std::int64_t n = v.ten_thousandths / 10000;
  return n >= lo && n <= hi;
}
bool in_range(const Value& v, double lo, double hi) {
  if (v.format != Value::Format::decimal) return false;
  double x = v.number();
  return x >= lo && x <= hi;
}
}  // namespace

SimulatorOptions SimulatorOptions::from_profile(const profile::Drive& drive) {
  SimulatorOptions o;
  o.address = drive.address;
  o.motor = MotorParameters::from_profile(drive);
  o.settings.max_frequency_hz = drive.max_frequency_hz;
  o.settings.accel_time_s = drive.accel_time_s;
  o.settings.decel_time_s = drive.decel_time_s;
  o.settings.slip_compensation_pct = drive.slip_compensation ? 100.0 : 0.0;
  if (drive.watchdog_s > 0) o.watchdog_ms = drive.watchdog_s * 1000.0;
  o.overcurrent_trip_A = 2.0 * o.motor.rated_current_A;
  return o;
}

SimulatedDrive::SimulatedDrive(SimulatorOptions options, CodeTable table)
    : options_(options), table_(std::move(table)), motor_(options.motor) {
  check_address(options_.address);
  const MotorParameters& m = options_.motor;
  auto store = [&](std::string_view key, Value v) {
    if (table_.has_code(key)) stored_[table_.value(key)] = std::move(v);
  };
  store("address", Value::decimal(options_.address));
  store("operating_mode", Value::decimal(3));
  store("min_frequency", Value::decimal(0));
  store("max_frequency", Value::decimal(options_.settings.max_frequency_hz));
  store("accel_time", Value::decimal(options_.settings.accel_time_s));
  store("decel_time", Value::decimal(options_.settings.decel_time_s));
  store("control_mode", Value::decimal(2));
  store("slip_compensation", Value::decimal(options_.settings.slip_compensation_pct));
  store("jog_frequency", Value::decimal(20));
  store("controller_enable", Value::decimal(0));
  store("frequency_setpoint", Value::decimal(0));
  store("motor_rated_speed", Value::decimal(60.0 * 50.0 / m.pole_pairs - m.rated_slip_rpm));
  store("motor_rated_current", Value::decimal(m.rated_current_A));
  store("motor_rated_frequency", Value::decimal(50));
  store("motor_rated_voltage", Value::decimal(400));
  store("motor_cos_phi", Value::decimal(0.75));
  store("quick_stop_time", Value::decimal(1));
  store("baud_rate", Value::decimal(0));
  store("comm_monitoring", Value::decimal(table_.value("comm_monitoring_off")));
  store("comm_monitoring_time", Value::decimal(options_.watchdog_ms));
  store("control_word", Value::hex_word(0));
  store("software_id", Value::string("82EV rheo simulator"));
}

void SimulatedDrive::set_load(std::shared_ptr<const LoadTorque> load) {
  std::lock_guard lock(mutex_);
  motor_.set_load(std::move(load));
}

void SimulatedDrive::inject_parity_errors(unsigned telegrams) {
  std::lock_guard lock(mutex_);
  parity_errors_ += telegrams;
}

void SimulatedDrive::set_hardware_enable(bool enabled) {
  std::lock_guard lock(mutex_);
  hardware_enable_ = enabled;
}

void SimulatedDrive::trip(std::string_view fault_name) {
  std::lock_guard lock(mutex_);
  trip_locked(table_.fault_number(fault_name));
}

void SimulatedDrive::trip_locked(int fault) {
  if (tripped_) return;
  tripped_ = true;
  fault_ = fault;
  history_[2] = history_[1];
  history_[1] = history_[0];
  history_[0] = fault;
}

std::string SimulatedDrive::key_of(int code) const {
  const TableEntry* e = table_.find_code(code);
  return e ? e->key : std::string();
}

bool SimulatedDrive::running_locked() const {
  auto enable = stored_.find(table_.value("controller_enable"));
  bool enabled = enable != stored_.end() && enable->second.ten_thousandths == 10000;
  return enabled && hardware_enable_ && !control_word_inhibit_ && !tripped_;
}

void SimulatedDrive::advance_locked(double now_s) {
  if (now_s <= now_s_) return;
  auto number = [&](std::string_view key, double fallback) {
    if (!table_.has_code(key)) return fallback;
    auto it = stored_.find(table_.value(key));
    return it == stored_.end() ? fallback : it->second.number();
  };
  // Codes change only in receive(), never inside one advance: read them once.
  bool monitoring = number("comm_monitoring", 0) == table_.value("comm_monitoring_trip");
  DriveSettings s;
  s.max_frequency_hz = number("max_frequency", options_.settings.max_frequency_hz);
  s.accel_time_s = number("accel_time", options_.settings.accel_time_s);
  s.decel_time_s = quick_stop_ ? number("quick_stop_time", 1) : number("decel_time", options_.settings.decel_time_s);
  s.slip_compensation_pct = number("slip_compensation", 0);
  double setpoint = quick_stop_ ? 0.0 : number("frequency_setpoint", 0);
  int ce0 = table_.fault_number("CE0");
  while (now_s_ < now_s) {
    double dt = std::min(options_.step_s, now_s - now_s_);
    now_s_ += dt;
    if (monitoring && !tripped_ && (now_s_ - last_telegram_s_) * 1000.0 > options_.watchdog_ms) trip_locked(ce0);
    bool running = running_locked();
    motor_.step(dt, setpoint, running, s);
    if (running && motor_.current_A() > options_.overcurrent_trip_A)
      trip_locked(table_.fault_number(motor_.ramping() ? "OC3" : "OC5"));
  }
}

void SimulatedDrive::advance_to(double now_s) {
  std::lock_guard lock(mutex_);
  advance_locked(now_s);
}

Bytes SimulatedDrive::receive(std::span<const std::uint8_t> bytes, double now_s) {
  std::lock_guard lock(mutex_);
  advance_locked(now_s);
  Bytes out;
  std::size_t garbled_before = decoder_.garbled();
  for (std::uint8_t b : bytes) {
    auto request = decoder_.feed(b);
    if (!request) continue;
    if (auto reply = handle(*request)) {
      Bytes r = encode(*reply);
      out.insert(out.end(), r.begin(), r.end());
    }
  }
  counters_.garbled += static_cast<unsigned>(decoder_.garbled() - garbled_before);
  return out;
}

std::optional<Reply> SimulatedDrive::handle(const DecodedRequest& request) {
  int own = options_.address;
  bool group = is_group_address(request.address) && (request.address == 0 || request.address == own / 10 * 10);
  if (request.address != own && !group) return std::nullopt;  // another drive's telegram
  if (group) {
    // Broadcasts and group telegrams are never answered [2102 p.56]; only writes mean anything.
    if (request.kind == DecodedRequest::Kind::write && write_code(request.code.code, request.value)) {
      ++counters_.broadcasts;
      last_telegram_s_ = now_s_;
    }
    return std::nullopt;
  }
  if (parity_errors_ > 0) {
    --parity_errors_;
    if (request.kind == DecodedRequest::Kind::read) {
      ++counters_.check_errors;
      return Reply{ReplyKind::check_error, request.code, {}};
    }
    ++counters_.naks;
    return Reply{ReplyKind::nak, {}, {}};
  }
  if (request.kind == DecodedRequest::Kind::bad_write) {
    ++counters_.naks;
    return Reply{ReplyKind::nak, {}, {}};
  }
  ++counters_.telegrams;
  last_telegram_s_ = now_s_;
  if (request.kind == DecodedRequest::Kind::read) {
    std::optional<Value> v = request.code.subcode == 0 ? read_code(request.code.code) : std::nullopt;
    if (!v) return Reply{ReplyKind::unknown_code, request.code, {}};
    return Reply{ReplyKind::value, request.code, *v};
  }
  if (request.code.subcode != 0 || !write_code(request.code.code, request.value)) {
    ++counters_.naks;
    return Reply{ReplyKind::nak, {}, {}};
  }
  return Reply{ReplyKind::ack, {}, {}};
}

std::optional<Value> SimulatedDrive::read_code(int code) const {
  std::string key = key_of(code);
  bool running = running_locked();
  if (key == "output_frequency") return Value::decimal(motor_.output_frequency_hz());
  if (key == "motor_current") return Value::decimal(std::round(motor_.current_A() * 100.0) / 100.0);
  if (key == "output_voltage") return Value::decimal(std::round(400.0 * std::abs(motor_.output_frequency_hz()) / 50.0));
  if (key == "dc_bus_voltage") return Value::decimal(565);
  if (key == "heatsink_temperature") return Value::decimal(35);
  if (key == "trip_reset") return Value::decimal(tripped_ ? 1 : 0);
  if (key == "current_fault") return Value::decimal(tripped_ ? fault_ : 0);
  if (key == "fault_history_1") return Value::decimal(history_[0]);
  if (key == "fault_history_2") return Value::decimal(history_[1]);
  if (key == "fault_history_3") return Value::decimal(history_[2]);
  if (key == "status_word") {
    StatusWord s;
    s.pulse_inhibit = !running;
    s.controller_inhibited = !running && !tripped_;
    s.at_setpoint = running && !motor_.ramping();
    s.zero_speed = std::abs(motor_.output_frequency_hz()) < 0.01;
    s.ccw = motor_.output_frequency_hz() < 0;
    s.ready = !tripped_;
    s.controller_state = tripped_  ? table_.value("state_trip")
                         : running ? table_.value("state_operation_enabled")
                                   : table_.value("state_operation_inhibited");
    return Value::hex_word(table_.encode_status(s));
  }
  auto it = stored_.find(code);
  if (it == stored_.end()) return std::nullopt;
  return it->second;
}

bool SimulatedDrive::write_code(int code, const Value& value) {
  std::string key = key_of(code);
  auto it = stored_.find(code);
  const TableEntry* entry = table_.find_code(code);
  if (entry && entry->access == Access::read_only) return false;
  if (key == "trip_reset") {
    if (!is_integer(value, table_.value("trip_reset_value"), table_.value("trip_reset_value"))) return false;
    tripped_ = false;
    fault_ = 0;
    last_telegram_s_ = now_s_;
    return true;
  }
  if (it == stored_.end()) return false;  // no such code
  double f_max = stored_.count(table_.value("max_frequency")) ? stored_[table_.value("max_frequency")].number() : 650;
  bool ok = true;
  if (key == "controller_enable")
    ok = is_integer(value, 0, 1);
  else if (key == "frequency_setpoint")
    ok = in_range(value, -f_max, f_max);
  else if (key == "max_frequency")
    ok = in_range(value, 7.5, 650);
  else if (key == "min_frequency")
    ok = in_range(value, 0, f_max);
  else if (key == "accel_time" || key == "decel_time" || key == "quick_stop_time")
    ok = in_range(value, 0, 1300);
  else if (key == "slip_compensation")
    ok = in_range(value, -50, 200);
  else if (key == "comm_monitoring")
    ok = is_integer(value, table_.value("comm_monitoring_off"), table_.value("comm_monitoring_off")) ||
         is_integer(value, table_.value("comm_monitoring_trip"), table_.value("comm_monitoring_trip"));
  else if (key == "address")
    ok = is_integer(value, 1, 99) && !is_group_address(static_cast<int>(value.number()));
  else if (key == "control_word")
    ok = is_integer(value, 0, 0xFFFF);
  else if (key == "software_id")
    ok = false;  // the drive only sends strings [2102 p.51]
  else
    ok = value.format == Value::Format::decimal;
  if (!ok) return false;
  if (key == "control_word") {
    ControlWord c = table_.decode_control(static_cast<std::uint16_t>(value.number()));
    bool was_reset = table_.decode_control(static_cast<std::uint16_t>(it->second.number())).trip_reset;
    control_word_inhibit_ = c.inhibit;
    quick_stop_ = c.quick_stop;
    if (c.trip_set) trip_locked(table_.fault_number("EEr"));
    if (c.trip_reset && !was_reset) {
      tripped_ = false;
      fault_ = 0;
    }
    it->second = Value::hex_word(static_cast<std::uint16_t>(value.number()));
    return true;
  }
  if (key == "comm_monitoring") last_telegram_s_ = now_s_;
  if (key == "address") options_.address = static_cast<int>(value.number());
  it->second = value;
  return true;
}

SimulatedDriveState SimulatedDrive::state_locked() const {
  SimulatedDriveState s = counters_;
  s.time_s = now_s_;
  auto enable = stored_.find(table_.value("controller_enable"));
  s.controller_enable = enable != stored_.end() && enable->second.ten_thousandths == 10000;
  s.hardware_enable = hardware_enable_;
  s.control_word_inhibit = control_word_inhibit_;
  s.running = running_locked();
  s.tripped = tripped_;
  s.fault = tripped_ ? fault_ : 0;
  s.fault_name = table_.fault_name(s.fault);
  auto monitoring = stored_.find(table_.value("comm_monitoring"));
  s.monitoring = monitoring != stored_.end() && monitoring->second.number() == table_.value("comm_monitoring_trip");
  auto setpoint = stored_.find(table_.value("frequency_setpoint"));
  s.setpoint_hz = setpoint != stored_.end() ? setpoint->second.number() : 0;
  s.output_hz = motor_.output_frequency_hz();
  s.motor_rpm = motor_.motor_speed_rpm();
  s.cell_rpm = motor_.cell_speed_rpm();
  s.current_A = motor_.current_A();
  return s;
}

SimulatedDriveState SimulatedDrive::state() const {
  std::lock_guard lock(mutex_);
  return state_locked();
}

std::string SimulatedDrive::status_line() const {
  SimulatedDriveState s = state();
  return fmt::format(
      "lenze-sim t={:.3f} enable={:d} running={:d} tripped={:d} fault={} monitoring={:d} setpoint_hz={:.4f} "
      "output_hz={:.4f} cell_rpm={:.3f} current_A={:.3f} telegrams={} broadcasts={}",
      s.time_s, s.controller_enable, s.running, s.tripped, s.fault_name, s.monitoring, s.setpoint_hz, s.output_hz,
      s.cell_rpm, s.current_A, s.telegrams, s.broadcasts);
}

}  // namespace rheo::daq::lenze
