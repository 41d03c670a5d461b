#pragma once
// The Lenze 8200 vector as the rig sees it: read and write any code, and the speed API (cell rpm
// through the gear ratio and pole pairs, enable/inhibit, actual frequency, current, status word,
// faults, TRIP reset, ramps, communication monitoring). RS-485 half-duplex discipline: one request
// outstanding, each with a bounded reply timeout and a bounded number of repeats.
#include <array>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>

#include "daq/lenze/codes.hpp"
#include "daq/lenze/protocol.hpp"
#include "daq/transport/transport.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::daq::lenze {

class DriveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// No valid reply after every repeat: treat the link as lost.
class NoReply : public DriveError {
 public:
  using DriveError::DriveError;
};
// NAK after every repeat: value out of range, read-only code, or the line garbles every try.
class Refused : public DriveError {
 public:
  using DriveError::DriveError;
};
// STX C1 C2 EOT: the drive has no such code.
class NoSuchCode : public DriveError {
 public:
  using DriveError::DriveError;
};
// The drive reports a TRIP; the operator resets it, never the program on its own.
class DriveTripped : public DriveError {
 public:
  using DriveError::DriveError;
};

struct DriverConfig {
  int address = 1;
  std::chrono::milliseconds reply_timeout{100};
  unsigned retries = 2;  // repeats after the first try
  int pole_pairs = 2;
  double gear_ratio = 1;         // motor rpm / cell rpm
  double rated_slip_rpm = 0;     // motor shaft, at rated torque
  double max_frequency_hz = 50;  // C0011: setpoints above are refused before they are sent
  double accel_time_s = 1;
  double decel_time_s = 1;
  bool drive_compensates_slip = false;  // C0021 set on the drive
  bool host_slip_correction = false;    // the host adds its own slip estimate to C0046
  double watchdog_s = 0;                // communication monitoring wanted; 0 = off

  static DriverConfig from_profile(const profile::Drive& drive);
};

// Speed as far as a drive without an encoder can tell it.
struct SpeedReading {
  double setpoint_rpm = 0;         // what was asked for at the cell
  double output_frequency_hz = 0;  // C0050
  double current_A = 0;            // C0054
  double torque_fraction = 0;      // of rated torque, inferred from the current
  double slip_rpm = 0;             // motor shaft, estimated
  double cell_rpm = 0;             // (60 f / p - slip) / i, an estimate
  double error_pct = 0;            // (cell_rpm - setpoint_rpm) / setpoint_rpm
  bool slip_known = false;         // false when the rated current could not be read
};

struct InhibitOutcome {
  bool acknowledged = false;  // the addressed drive ACKed C0040 = 0
  bool broadcast_sent = false;
  std::string problem;  // why the addressed write failed
};

class Driver {
 public:
  Driver(Transport& link, DriverConfig options, CodeTable table = {});

  // Any code. Throws NoReply, Refused, NoSuchCode, or ProtocolError for a bad code.
  Value read(const CodeRef& code);
  void write(const CodeRef& code, const Value& value);
  // SEND to a group address (0 = all drives, x0 = group x); never answered.
  void broadcast(const CodeRef& code, const Value& value, int group_address = 0);

  double read_number(std::string_view key);
  void write_number(std::string_view key, double value);

  // f = p n_cell i / 60 (synchronous speed; lecom-protocol.md §5, physics-catalogue C11).
  double frequency_for_cell_rpm(double cell_rpm) const;
  // Writes C0046 for the cell speed; with host_slip_correction adds the latest slip estimate.
  void set_cell_speed_rpm(double cell_rpm);
  double cell_setpoint_rpm() const { return setpoint_rpm_; }
  // Re-reads frequency and current and, with host_slip_correction, trims C0046 by the slip
  // estimate. Returns the reading it made.
  SpeedReading update_speed();
  SpeedReading read_speed();

  void enable();   // C0040 = 1
  void inhibit();  // C0040 = 0
  // C0040 = 0; if the addressed drive does not ACK, broadcast it to 00 and to the drive's group.
  // Never throws: it is the last thing an exit path does.
  InhibitOutcome inhibit_with_fallback() noexcept;

  double output_frequency_hz();
  double motor_current_A();
  StatusWord status();
  int current_fault();
  std::array<int, 3> fault_history();
  // "noEr", or "CE0 (communication error ...)".
  std::string describe_fault(int number) const;
  void reset_trip();  // C0043 = 0, then checks the status word: throws DriveTripped if still tripped
  void set_ramps(double accel_s, double decel_s);
  // C0126 on/off, and the time where the table knows its code. Throws NoSuchCode where the drive
  // has no monitoring.
  void set_comm_monitoring(bool on);

  const CodeTable& table() const { return table_; }
  const DriverConfig& options() const { return options_; }
  unsigned repeats() const { return repeats_; }  // telegrams sent again after a bad or missing reply

 private:
  Reply transact(const Bytes& request, const CodeRef& code, bool is_read);
  // Half duplex: whoever holds the line has the one request outstanding. A second thread (the
  // exit path inhibiting while a poll is in flight) waits at most one telegram's full budget.
  std::unique_lock<std::timed_mutex> take_line();

  Transport& link_;
  std::timed_mutex line_;
  DriverConfig options_;
  CodeTable table_;
  ReplyDecoder decoder_;
  double setpoint_rpm_ = 0;
  double slip_correction_hz_ = 0;
  double rated_current_A_ = -1;  // read from C0088 on first need; 0 = unavailable
  unsigned repeats_ = 0;
};

}  // namespace rheo::daq::lenze
