#include "daq/lenze/codes.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "core/error.hpp"

namespace rheo::daq::lenze {
namespace {

using F = Value::Format;
using A = Access;

TableEntry code(std::string key, int number, F format, A access, std::string unit, std::string meaning, bool verified) {
  return {std::move(key),  EntryKind::code,    number,   format, access,
          std::move(unit), std::move(meaning), verified, false};
}
TableEntry constant(std::string key, EntryKind kind, int value, std::string meaning, bool verified = false) {
  return {std::move(key), kind, value, F::decimal, A::read_only, "", std::move(meaning), verified, false};
}

// Sources: lecom-protocol.md §3 (codes; [2102], [2178], [2141] where verified), §3 status-word
// layout [SMV-DP] assumed for the 8200 vector, §4 fault list. Fault numbers as C0161 reports
// them are not established anywhere in the reference: they are recalled, all [unverified].
std::vector<TableEntry> default_entries() {
  return {
      code("address", 9, F::decimal, A::read_write, "", "drive address C0009", true),
      code("operating_mode", 1, F::decimal, A::read_write, "", "operating mode / setpoint source (must select LECOM)",
           false),
      code("min_frequency", 10, F::decimal, A::read_write, "Hz", "minimum output frequency", false),
      code("max_frequency", 11, F::decimal, A::read_write, "Hz", "maximum output frequency", true),
      code("accel_time", 12, F::decimal, A::read_write, "s", "acceleration time 0 -> f max", true),
      code("decel_time", 13, F::decimal, A::read_write, "s", "deceleration time f max -> 0", false),
      code("control_mode", 14, F::decimal, A::read_write, "", "V/f linear, V/f square, vector control", false),
      code("slip_compensation", 21, F::decimal, A::read_write, "%", "slip compensation, % of rated slip", false),
      code("jog_frequency", 39, F::decimal, A::read_write, "Hz", "JOG frequency", true),
      code("controller_enable", 40, F::decimal, A::read_write, "", "0 = controller inhibited, 1 = enabled", true),
      code("trip_reset", 43, F::decimal, A::read_write, "", "reads 1 while tripped; write 0 to reset", false),
      code("frequency_setpoint", 46, F::decimal, A::read_write, "Hz", "frequency setpoint, signed", true),
      code("output_frequency", 50, F::decimal, A::read_only, "Hz", "actual output frequency", false),
      code("output_voltage", 52, F::decimal, A::read_only, "V", "output voltage", false),
      code("dc_bus_voltage", 53, F::decimal, A::read_only, "V", "DC bus voltage", false),
      code("motor_current", 54, F::decimal, A::read_only, "A", "motor current", false),
      code("heatsink_temperature", 61, F::decimal, A::read_only, "degC", "heatsink temperature", false),
      code("operating_status", 68, F::hex, A::read_only, "", "operating status, bit-coded (e.g. H0900)", true),
      code("motor_rated_speed", 87, F::decimal, A::read_write, "rpm", "motor rated speed", false),
      code("motor_rated_current", 88, F::decimal, A::read_write, "A", "motor rated current", false),
      code("motor_rated_frequency", 89, F::decimal, A::read_write, "Hz", "motor rated frequency", false),
      code("motor_rated_voltage", 90, F::decimal, A::read_write, "V", "motor rated voltage", false),
      code("motor_cos_phi", 91, F::decimal, A::read_write, "", "motor cos phi", false),
      code("quick_stop_time", 105, F::decimal, A::read_write, "s", "quick-stop deceleration time", false),
      code("baud_rate", 125, F::decimal, A::read_write, "", "LECOM baud rate: 0=9600 1=4800 2=2400 3=1200 4=19200",
           false),
      code("comm_monitoring", 126, F::decimal, A::read_write, "",
           "communication monitoring: off, or CE0 trip on silence", false),
      code(
          "comm_monitoring_time", -1, F::decimal, A::read_write, "ms",
          "time of silence before CE0; no code established for 8200 + 2102: set it on the drive, or name the code here",
          false),
      code("control_word", 135, F::hex, A::read_write, "", "control word, bit-coded", true),
      code("status_word", 150, F::hex, A::read_only, "", "status word, bit-coded", true),
      code("current_fault", 161, F::decimal, A::read_only, "", "current fault number", false),
      code("fault_history_1", 162, F::decimal, A::read_only, "", "last fault", false),
      code("fault_history_2", 163, F::decimal, A::read_only, "", "last fault but one", false),
      code("fault_history_3", 164, F::decimal, A::read_only, "", "last fault but two", false),
      code("software_id", 200, F::string, A::read_only, "", "software identification", false),

      constant("status_bit_pulse_inhibit", EntryKind::status_bit, 1, "1 = output pulses inhibited"),
      constant("status_bit_current_limit", EntryKind::status_bit, 2, "1 = current limit reached"),
      constant("status_bit_at_setpoint", EntryKind::status_bit, 4, "1 = output frequency = setpoint"),
      constant("status_bit_above_threshold", EntryKind::status_bit, 5, "1 = above frequency threshold"),
      constant("status_bit_zero_speed", EntryKind::status_bit, 6, "1 = output frequency 0"),
      constant("status_bit_controller_inhibited", EntryKind::status_bit, 7, "1 = controller inhibited"),
      constant("status_state_shift", EntryKind::status_bit, 8, "lowest bit of the 4-bit controller state"),
      constant("status_bit_overtemperature", EntryKind::status_bit, 12, "1 = overtemperature warning"),
      constant("status_bit_dc_overvoltage", EntryKind::status_bit, 13, "1 = DC bus overvoltage"),
      constant("status_bit_ccw", EntryKind::status_bit, 14, "1 = counter-clockwise"),
      constant("status_bit_ready", EntryKind::status_bit, 15, "1 = ready"),
      constant("state_operation_inhibited", EntryKind::state, 3, "controller state: operation inhibited"),
      constant("state_operation_enabled", EntryKind::state, 6, "controller state: operation enabled"),
      constant("state_trip", EntryKind::state, 8, "controller state: TRIP"),
      constant("control_bit_ccw", EntryKind::control_bit, 2, "direction: 1 = counter-clockwise"),
      constant("control_bit_quick_stop", EntryKind::control_bit, 3, "1 = quick stop"),
      constant("control_bit_inhibit", EntryKind::control_bit, 9, "1 = controller inhibit (CINH)"),
      constant("control_bit_trip_set", EntryKind::control_bit, 10, "1 = TRIP-SET (external fault EEr)"),
      constant("control_bit_trip_reset", EntryKind::control_bit, 11, "0 -> 1 = TRIP-RESET"),
      constant("comm_monitoring_off", EntryKind::setting, 0, "C0126 value: monitoring off"),
      constant("comm_monitoring_trip", EntryKind::setting, 1, "C0126 value: CE0 TRIP (pulse inhibit) on silence"),
      constant("trip_reset_value", EntryKind::setting, 0, "value written to C0043 to reset a TRIP"),
      constant("motor_no_load_current_pct", EntryKind::setting, 60,
               "host assumption: magnetising (no-load) current, % of rated current; torque ~ sqrt(I^2 - I0^2)"),

      constant("fault_noEr", EntryKind::fault, 0, "no fault"),
      constant("fault_OC1", EntryKind::fault, 11, "short circuit at the output"),
      constant("fault_OC2", EntryKind::fault, 12, "earth fault"),
      constant("fault_OC3", EntryKind::fault, 13, "overload during acceleration or deceleration"),
      constant("fault_OC5", EntryKind::fault, 15, "drive Ixt overload"),
      constant("fault_OC6", EntryKind::fault, 16, "motor I2t overload"),
      constant("fault_LP1", EntryKind::fault, 32, "motor phase failure"),
      constant("fault_OH", EntryKind::fault, 50, "heatsink overtemperature"),
      constant("fault_OH3", EntryKind::fault, 53, "motor PTC"),
      constant("fault_OH4", EntryKind::fault, 54, "heatsink temperature warning"),
      constant("fault_CE0", EntryKind::fault, 61, "communication error of the automation interface (LECOM module)"),
      constant("fault_CCr", EntryKind::fault, 71, "system fault"),
      constant("fault_Pr", EntryKind::fault, 72, "parameter transfer fault"),
      constant("fault_rSt", EntryKind::fault, 76, "more than 8 automatic TRIP resets in 10 min"),
      constant("fault_EEr", EntryKind::fault, 91, "external fault (TRIP-SET)"),
      constant("fault_H05", EntryKind::fault, 105, "internal fault"),
      constant("fault_H07", EntryKind::fault, 107, "internal fault"),
      constant("fault_OU", EntryKind::fault, 1020, "DC bus overvoltage (deceleration ramp too short?)"),
      constant("fault_LU", EntryKind::fault, 1030, "DC bus undervoltage (clears when the voltage returns)"),
  };
}

bool bit(std::uint16_t raw, int position) { return position >= 0 && position < 16 && ((raw >> position) & 1u) != 0; }
void set_bit(std::uint16_t& raw, int position, bool on) {
  if (on && position >= 0 && position < 16) raw = static_cast<std::uint16_t>(raw | (1u << position));
}

}  // namespace

CodeTable::CodeTable() : entries_(default_entries()) {}

CodeTable CodeTable::for_drive(const profile::Drive& drive, const std::string& source) {
  CodeTable table;
  for (const auto& [key, number] : drive.codes) {
    try {
      table.override_value(key, number);
    } catch (const std::invalid_argument& e) {
      throw InputError({source, 0, "drive.codes." + key}, e.what());
    }
  }
  return table;
}

void CodeTable::override_value(std::string_view key, int value) {
  for (auto& e : entries_) {
    if (e.key != key) continue;
    e.value = value;
    e.overridden = true;
    return;
  }
  std::string known;
  for (const auto& e : entries_) known += (known.empty() ? "" : ", ") + e.key;
  throw std::invalid_argument(
      fmt::format("'{}' is not an entry of the LECOM code table; expected one of: {}", key, known));
}

const TableEntry& CodeTable::entry(std::string_view key) const {
  for (const auto& e : entries_)
    if (e.key == key) return e;
  throw std::invalid_argument(fmt::format("'{}' is not an entry of the LECOM code table", key));
}

CodeRef CodeTable::code(std::string_view key) const {
  const TableEntry& e = entry(key);
  if (e.kind != EntryKind::code) throw std::invalid_argument(fmt::format("'{}' is not a code", key));
  if (e.value < 0)
    throw ProtocolError(fmt::format(
        "no LECOM code is known for '{}' on this drive ({}); name it in the profile's [drive.codes]", key, e.meaning));
  return CodeRef{e.value, 0, e.value > max_standard_code};
}

const TableEntry* CodeTable::find_code(int number) const {
  for (const auto& e : entries_)
    if (e.kind == EntryKind::code && e.value == number) return &e;
  return nullptr;
}

StatusWord CodeTable::decode_status(std::uint16_t raw) const {
  StatusWord s;
  s.raw = raw;
  s.pulse_inhibit = bit(raw, value("status_bit_pulse_inhibit"));
  s.current_limit = bit(raw, value("status_bit_current_limit"));
  s.at_setpoint = bit(raw, value("status_bit_at_setpoint"));
  s.above_threshold = bit(raw, value("status_bit_above_threshold"));
  s.zero_speed = bit(raw, value("status_bit_zero_speed"));
  s.controller_inhibited = bit(raw, value("status_bit_controller_inhibited"));
  int shift = value("status_state_shift");
  s.controller_state = shift >= 0 && shift <= 12 ? (raw >> shift) & 0xF : 0;
  s.overtemperature = bit(raw, value("status_bit_overtemperature"));
  s.dc_overvoltage = bit(raw, value("status_bit_dc_overvoltage"));
  s.ccw = bit(raw, value("status_bit_ccw"));
  s.ready = bit(raw, value("status_bit_ready"));
  return s;
}

std::uint16_t CodeTable::encode_status(const StatusWord& s) const {
  std::uint16_t raw = 0;
  set_bit(raw, value("status_bit_pulse_inhibit"), s.pulse_inhibit);
  set_bit(raw, value("status_bit_current_limit"), s.current_limit);
  set_bit(raw, value("status_bit_at_setpoint"), s.at_setpoint);
  set_bit(raw, value("status_bit_above_threshold"), s.above_threshold);
  set_bit(raw, value("status_bit_zero_speed"), s.zero_speed);
  set_bit(raw, value("status_bit_controller_inhibited"), s.controller_inhibited);
  int shift = value("status_state_shift");
  if (shift >= 0 && shift <= 12) raw = static_cast<std::uint16_t>(raw | ((s.controller_state & 0xF) << shift));
  set_bit(raw, value("status_bit_overtemperature"), s.overtemperature);
  set_bit(raw, value("status_bit_dc_overvoltage"), s.dc_overvoltage);
  set_bit(raw, value("status_bit_ccw"), s.ccw);
  set_bit(raw, value("status_bit_ready"), s.ready);
  return raw;
}

ControlWord CodeTable::decode_control(std::uint16_t raw) const {
  ControlWord c;
  c.ccw = bit(raw, value("control_bit_ccw"));
  c.quick_stop = bit(raw, value("control_bit_quick_stop"));
  c.inhibit = bit(raw, value("control_bit_inhibit"));
  c.trip_set = bit(raw, value("control_bit_trip_set"));
  c.trip_reset = bit(raw, value("control_bit_trip_reset"));
  return c;
}

std::uint16_t CodeTable::encode_control(const ControlWord& c) const {
  std::uint16_t raw = 0;
  set_bit(raw, value("control_bit_ccw"), c.ccw);
  set_bit(raw, value("control_bit_quick_stop"), c.quick_stop);
  set_bit(raw, value("control_bit_inhibit"), c.inhibit);
  set_bit(raw, value("control_bit_trip_set"), c.trip_set);
  set_bit(raw, value("control_bit_trip_reset"), c.trip_reset);
  return raw;
}

std::string CodeTable::describe(const StatusWord& s) const {
  std::string state = fmt::format("state {}", s.controller_state);
  if (s.controller_state == value("state_operation_enabled"))
    state += " (operation enabled)";
  else if (s.controller_state == value("state_operation_inhibited"))
    state += " (operation inhibited)";
  else if (s.controller_state == value("state_trip"))
    state += " (TRIP)";
  std::string out = fmt::format("{}, {}, {}", s.ready ? "ready" : "not ready",
                                s.controller_inhibited ? "controller inhibited" : "controller enabled",
                                s.pulse_inhibit ? "pulses off" : "pulses on");
  if (s.at_setpoint) out += ", at setpoint";
  if (s.zero_speed) out += ", zero speed";
  if (s.current_limit) out += ", CURRENT LIMIT";
  if (s.overtemperature) out += ", OVERTEMPERATURE WARNING";
  if (s.dc_overvoltage) out += ", DC BUS OVERVOLTAGE";
  out += s.ccw ? ", CCW" : ", CW";
  return out + ", " + state;
}

std::string CodeTable::fault_name(int number) const {
  for (const auto& e : entries_)
    if (e.kind == EntryKind::fault && e.value == number) return e.key.substr(6);
  return fmt::format("fault {}", number);
}

std::string CodeTable::fault_meaning(int number) const {
  for (const auto& e : entries_)
    if (e.kind == EntryKind::fault && e.value == number) return e.meaning;
  return "";
}

int CodeTable::fault_number(std::string_view name) const { return value(fmt::format("fault_{}", name)); }

}  // namespace rheo::daq::lenze
