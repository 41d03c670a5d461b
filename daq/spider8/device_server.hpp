#pragma once
// A simulated SPIDER8 behind a link: reads command lines, answers through SimulatedDevice,
// optionally paced to the configured baud rate (11 bits per byte at 8E1), and injects faults on
// request from any thread.
//
//   DeviceServer sim(options, std::make_shared<ConstantSignal>(...));
//   auto endpoint = open_device_endpoint("pty");     // or "tcp:4001"
//   std::jthread t([&] { sim.run(*endpoint, stop); });  // driver opens endpoint->address()
//   sim.faults().disconnect_for(500ms);
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>

#include "daq/spider8/simulated_device.hpp"
#include "daq/transport/device_endpoint.hpp"
#include "daq/transport/transport.hpp"

namespace rheo::daq::spider8 {

// Faults a test (or `rheo serve spider8 --fault ...`) injects. Thread-safe.
class ServerFaults {
 public:
  using ms = std::chrono::milliseconds;
  // The next n command lines arrive with a parity error: "?" and EST? 10001.
  void parity_errors(unsigned n) { parity_errors_ += n; }
  // The next n command lines arrive garbled: "?" and EST? 10003 (unknown command).
  void unknown_commands(unsigned n) { unknown_commands_ += n; }
  // The ring overflows at once: MSV? status 5, EST? 10011.
  void overrun() { overrun_ = true; }
  // Deaf and mute for a while (cable pulled); with power_cycle the device comes back in the
  // reset state with its settings and acquisition lost.
  void disconnect_for(ms duration, bool power_cycle = false);
  // Every reply waits this long before it is sent.
  void slow_replies(ms delay) { reply_delay_ms_ = static_cast<int>(delay.count()); }
  // The next reply is preceded by n bytes of line noise.
  void garbage_before_next_reply(unsigned n) { garbage_bytes_ = n; }

 private:
  friend class DeviceServer;
  std::atomic<unsigned> parity_errors_{0};
  std::atomic<unsigned> unknown_commands_{0};
  std::atomic<bool> overrun_{false};
  std::atomic<int> reply_delay_ms_{0};
  std::atomic<unsigned> garbage_bytes_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point deaf_until_{};
  bool power_cycle_ = false;
  bool disconnect_pending_ = false;
};

struct ServerStats {
  std::uint64_t commands = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t rows_produced = 0;
  std::uint64_t overruns = 0;
  std::uint64_t connections = 0;
};

class DeviceServer {
 public:
  DeviceServer(SimulatorOptions options, std::shared_ptr<SignalSource> signals, bool pace_to_baud = true);

  // Serves one connection until `stop` or until the link is lost (then returns).
  void serve(Transport& link, const std::atomic<bool>& stop);
  // Accepts connections on the endpoint and serves them one after another until `stop`.
  void run(DeviceEndpoint& endpoint, const std::atomic<bool>& stop);

  ServerFaults& faults() { return faults_; }
  ServerStats stats() const;

 private:
  void handle_line(Transport& out, std::string_view line, bool line_error);

  mutable std::mutex mutex_;  // guards device_ and stats_ against stats() from other threads
  SimulatedDevice device_;
  bool pace_;
  ServerFaults faults_;
  ServerStats stats_;
  std::uint64_t seed_;
  std::chrono::milliseconds bdr_reset_;
};

}  // namespace rheo::daq::spider8
