#pragma once
// The 8200 vector's LECOM code table as data: which code number a quantity lives at, its value
// format, the bit maps of the control and status words, the fault numbers, and the few host-side
// assumptions the speed estimate needs. Most entries are [unverified] in
// docs/reference/lecom-protocol.md §3-4; all of them are here and nowhere else, and a rig
// profile's [drive.codes] map (name = integer) overrides any of them without a rebuild.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "daq/lenze/protocol.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::daq::lenze {

enum class EntryKind {
  code,         // a LECOM code number
  status_bit,   // bit position in the status word C0150
  control_bit,  // bit position in the control word C0135
  state,        // a value of the controller-state field (status word bits 8-11)
  fault,        // a fault number as C0161-C0164 report it
  setting,      // a selection value or a host-side assumption
};

enum class Access { read_only, read_write };

struct TableEntry {
  std::string key;  // the name a profile overrides: "output_frequency", "status_bit_ready", "fault_OC1"
  EntryKind kind = EntryKind::code;
  int value = 0;  // code number, bit position, fault number, ...; -1 = not known on this drive
  Value::Format format = Value::Format::decimal;  // codes only: how the drive sends the value
  Access access = Access::read_write;             // codes only
  std::string unit;
  std::string meaning;
  bool verified = false;  // checked in a Lenze source (lecom-protocol.md); false = [unverified]
  bool overridden = false;
};

struct StatusWord {
  std::uint16_t raw = 0;
  bool pulse_inhibit = false;
  bool current_limit = false;
  bool at_setpoint = false;
  bool above_threshold = false;
  bool zero_speed = false;
  bool controller_inhibited = false;
  int controller_state = 0;  // bits 8-11
  bool overtemperature = false;
  bool dc_overvoltage = false;
  bool ccw = false;
  bool ready = false;
};

struct ControlWord {
  bool quick_stop = false;
  bool inhibit = false;
  bool trip_set = false;
  bool trip_reset = false;
  bool ccw = false;
};

class CodeTable {
 public:
  // The defaults of lecom-protocol.md.
  CodeTable();
  // Defaults with the profile's [drive.codes] applied; an unknown key is an InputError naming
  // `source` and drive.codes.<key>.
  static CodeTable for_drive(const profile::Drive& drive, const std::string& source);

  // Throws std::invalid_argument for a key not in the table.
  void override_value(std::string_view key, int value);

  const TableEntry& entry(std::string_view key) const;  // throws std::invalid_argument
  int value(std::string_view key) const { return entry(key).value; }
  // A code's reference; throws ProtocolError when the code is not known on this drive (-1).
  CodeRef code(std::string_view key) const;
  bool has_code(std::string_view key) const { return entry(key).value >= 0; }
  // The code entry with this number, if the table names it.
  const TableEntry* find_code(int number) const;
  const std::vector<TableEntry>& entries() const { return entries_; }

  StatusWord decode_status(std::uint16_t raw) const;
  std::uint16_t encode_status(const StatusWord& status) const;
  ControlWord decode_control(std::uint16_t raw) const;
  std::uint16_t encode_control(const ControlWord& control) const;
  // "ready, controller enabled, pulses on, at setpoint, CW, state 6 (operation enabled)".
  std::string describe(const StatusWord& status) const;

  // "OC1" for its number; "fault 123" when the table does not know it.
  std::string fault_name(int number) const;
  std::string fault_meaning(int number) const;  // "" when unknown
  // The number of a fault name ("CE0"); throws std::invalid_argument.
  int fault_number(std::string_view name) const;

 private:
  std::vector<TableEntry> entries_;
};

}  // namespace rheo::daq::lenze
