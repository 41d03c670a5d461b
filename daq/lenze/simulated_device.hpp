#pragma once
// A simulated Lenze 8200 vector behind LECOM: the same codec and code table as the driver, the
// motor model underneath, and the faults a host must survive (overcurrent TRIP, CE0 when the host
// falls silent with monitoring on, parity errors, unknown codes). No I/O and no clock of its own:
// receive() takes the bytes and the time they arrived; device_server.hpp puts it on a pty or TCP.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>

#include "daq/lenze/codes.hpp"
#include "daq/lenze/motor_model.hpp"
#include "daq/lenze/protocol.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::daq::lenze {

struct SimulatorOptions {
  int address = 1;
  MotorParameters motor;
  DriveSettings settings;
  double watchdog_ms = 1000;        // silence before CE0 once C0126 selects monitoring
  double overcurrent_trip_A = 3.0;  // TRIP OC3 (ramping) / OC5 (steady) above this current
  double step_s = 0.005;            // motor-model integration step

  // Address, motor and ramps from the profile's [drive]; slip compensation C0021 = 100 % when
  // the profile says the drive compensates.
  static SimulatorOptions from_profile(const profile::Drive& drive);
};

struct SimulatedDriveState {
  double time_s = 0;
  bool controller_enable = false;  // C0040
  bool hardware_enable = true;     // terminal X3/28
  bool control_word_inhibit = false;
  bool running = false;  // pulses on
  bool tripped = false;
  int fault = 0;  // C0161
  std::string fault_name;
  bool monitoring = false;  // C0126
  double setpoint_hz = 0;   // C0046
  double output_hz = 0;     // C0050
  double motor_rpm = 0;
  double cell_rpm = 0;
  double current_A = 0;
  unsigned telegrams = 0;   // valid telegrams addressed to this drive
  unsigned broadcasts = 0;  // valid group/broadcast writes taken
  unsigned garbled = 0;
  unsigned naks = 0;
  unsigned check_errors = 0;  // '?' replies sent
};

class SimulatedDrive {
 public:
  SimulatedDrive(SimulatorOptions options, CodeTable table);

  // Bytes from the host, arriving at `now_s`; returns what the drive sends back (often nothing).
  Bytes receive(std::span<const std::uint8_t> bytes, double now_s);
  // Runs the motor model and the watchdog up to `now_s`.
  void advance_to(double now_s);

  void set_load(std::shared_ptr<const LoadTorque> load);
  // The next `telegrams` telegrams addressed to this drive arrive with a parity error.
  void inject_parity_errors(unsigned telegrams);
  void set_hardware_enable(bool enabled);
  void trip(std::string_view fault_name);

  SimulatedDriveState state() const;
  // One line for standard output: "lenze-sim t=... enable=1 running=1 tripped=0 fault=noEr ...".
  std::string status_line() const;
  const CodeTable& table() const { return table_; }

 private:
  std::optional<Reply> handle(const DecodedRequest& request);
  std::optional<Value> read_code(int code) const;
  bool write_code(int code, const Value& value);  // false = NAK
  std::string key_of(int code) const;
  void trip_locked(int fault);
  void advance_locked(double now_s);
  bool running_locked() const;
  SimulatedDriveState state_locked() const;

  mutable std::mutex mutex_;
  SimulatorOptions options_;
  CodeTable table_;
  MotorModel motor_;
  RequestDecoder decoder_;
  std::map<int, Value> stored_;
  double now_s_ = 0;
  double last_telegram_s_ = 0;
  bool hardware_enable_ = true;
  bool control_word_inhibit_ = false;
  bool quick_stop_ = false;
  bool tripped_ = false;
  int fault_ = 0;
  int history_[3] = {0, 0, 0};
  unsigned parity_errors_ = 0;
  SimulatedDriveState counters_;
};

}  // namespace rheo::daq::lenze
