#pragma once
// The Lenze driver and its exit guard (DriveSafety) behind the engine's daq::Drive.
#include "daq/drive.hpp"
#include "daq/lenze/driver.hpp"
#include "daq/lenze/safety.hpp"

namespace rheo::daq::lenze {

class LenzeDrive final : public Drive {
 public:
  LenzeDrive(Transport& link, const DriverConfig& config) : driver_(link, config), safety_(driver_) {}

  void enable() override { safety_.enable(); }
  void set_cell_speed_rpm(double cell_rpm) override { driver_.set_cell_speed_rpm(cell_rpm); }
  double frequency_for_cell_rpm(double cell_rpm) const override { return driver_.frequency_for_cell_rpm(cell_rpm); }
  // The speed estimate, then the status word; the fault number and its meaning when tripped.
  DrivePoll poll() override;
  void keep_alive() override { driver_.status(); }
  DriveStopOutcome stop() override { return outcome(safety_.stop()); }
  DriveStopOutcome inhibit_now() noexcept override { return outcome(safety_.inhibit_now()); }
  // SIGINT and SIGTERM, once DriveSafety::install_signal_handlers() ran.
  std::optional<std::string> stop_requested() const override;

  Driver& driver() { return driver_; }

 private:
  static DriveStopOutcome outcome(const InhibitOutcome& o) { return {o.acknowledged, o.broadcast_sent, o.problem}; }
  Driver driver_;
  DriveSafety safety_;
};

}  // namespace rheo::daq::lenze
