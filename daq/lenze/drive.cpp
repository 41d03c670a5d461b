#include "daq/lenze/drive.hpp"

#include <fmt/format.h>

namespace rheo::daq::lenze {

DrivePoll LenzeDrive::poll() {
  DrivePoll out;
  const auto reading = driver_.update_speed();
  out.cell_rpm = reading.cell_rpm;
  out.output_frequency_hz = reading.output_frequency_hz;
  const auto status = driver_.status();
  out.at_setpoint = status.at_setpoint;
  if (status.controller_state == driver_.table().value("state_trip")) {
    const int fault = driver_.current_fault();
    out.fault = DriveFault{fault, driver_.describe_fault(fault)};
  }
  return out;
}

std::optional<std::string> LenzeDrive::stop_requested() const {
  if (!DriveSafety::stop_requested()) return std::nullopt;
  return fmt::format("stopped by signal {}", DriveSafety::stop_signal());
}

}  // namespace rheo::daq::lenze
