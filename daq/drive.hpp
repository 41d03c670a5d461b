#pragma once
// What the run engine asks of the cell's drive, whatever its make: enable, a cell speed, a poll
// of what it does, and the promise that every way out leaves it inhibited. daq/lenze/drive.hpp
// puts the Lenze driver and its safety guard behind it; another drive is a new folder with its
// own adapter, not an engine edit.
#include <optional>
#include <string>

namespace rheo::daq {

struct DriveFault {
  int code = 0;
  std::string meaning;  // as the drive's documentation names it
};

// One poll of the drive.
struct DrivePoll {
  double cell_rpm = 0;              // the drive's estimate at the cell
  double output_frequency_hz = 0;   // what the inverter puts out
  bool at_setpoint = false;         // the drive's ramp generator reports the setpoint reached
  std::optional<DriveFault> fault;  // the drive tripped
};

struct DriveStopOutcome {
  bool acknowledged = false;    // the drive confirmed the inhibit
  bool broadcast_sent = false;  // a fallback inhibit went to every drive on the bus
  std::string problem;          // why the addressed inhibit failed
};

class Drive {
 public:
  virtual ~Drive() = default;
  // Arms the exit guard, then enables at zero speed. Refuses a tripped drive.
  virtual void enable() = 0;
  virtual void set_cell_speed_rpm(double cell_rpm) = 0;
  // The drive's command value for a cell speed (its output frequency, Hz), for the record.
  virtual double frequency_for_cell_rpm(double cell_rpm) const = 0;
  virtual DrivePoll poll() = 0;
  // A cheap request that feeds the drive's communication watchdog; may throw.
  virtual void keep_alive() = 0;
  // The normal stop: ramp down, then inhibit.
  virtual DriveStopOutcome stop() = 0;
  // The exit path's inhibit, callable at any time. Never throws.
  virtual DriveStopOutcome inhibit_now() noexcept = 0;
  // Why the process wants the drive stopped now (a SIGINT or SIGTERM the drive's guard caught).
  virtual std::optional<std::string> stop_requested() const = 0;
};

}  // namespace rheo::daq
