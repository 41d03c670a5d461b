#pragma once
// Puts a SimulatedDrive on a DeviceEndpoint (pty, TCP, or the test loopback): one host at a time,
// replies after a short turnaround, the motor model running on the wall clock between telegrams.
#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <utility>

#include "daq/lenze/simulated_device.hpp"
#include "daq/transport/device_endpoint.hpp"

namespace rheo::daq::lenze {

struct ServerOptions {
  // Reply turnaround of the drive (lecom-protocol.md §7 assumes 5-20 ms).
  std::chrono::milliseconds reply_delay{5};
  // Simulated seconds per wall-clock second for the motor model and the watchdog (a dry run of a
  // whole plan runs many times faster than real time; 1 for a drive that stands in for hardware).
  double time_scale = 1;
  // Called with SimulatedDrive::status_line() whenever enable, running, trip, fault or monitoring
  // change, and once at the end.
  std::function<void(const std::string&)> on_status;
};

class DeviceServer {
 public:
  // `drive` outlives the server.
  explicit DeviceServer(SimulatedDrive& drive, ServerOptions options = {})
      : drive_(drive), options_(std::move(options)) {}
  // Accepts hosts on the endpoint and serves them one after another until `stop` becomes true.
  void run(DeviceEndpoint& endpoint, const std::atomic<bool>& stop);

 private:
  SimulatedDrive& drive_;
  ServerOptions options_;
};

}  // namespace rheo::daq::lenze
