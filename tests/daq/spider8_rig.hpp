#pragma once
// A simulated SPIDER8 on a thread and a link to it, for the driver tests: over a pty (the driver
// opens the slave like a serial port) or through the fault-injecting loopback.
#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "daq/spider8/device_server.hpp"
#include "daq/spider8/driver.hpp"
#include "daq/transport/device_endpoint.hpp"
#include "daq/transport/loopback.hpp"
#include "daq/transport/serial_transport.hpp"

namespace rheo::daq::spider8::testing {

enum class LinkKind { pty, loopback };

inline std::string to_string(LinkKind k) { return k == LinkKind::pty ? "pty" : "loopback"; }

class SimulatedRig {
 public:
  SimulatedRig(LinkKind kind, SimulatorOptions options, std::shared_ptr<SignalSource> signals, bool pace = true,
               SerialSettings host_settings = {9600, 8, Parity::even, 1})
      : kind_(kind), simulator_(std::move(options), std::move(signals), pace) {
    if (kind == LinkKind::pty) {
      endpoint_ = open_device_endpoint("pty");
      host_ = std::make_unique<SerialTransport>(endpoint_->address(), host_settings);
      thread_ = std::thread([this] { simulator_.run(*endpoint_, stop_); });
    } else {
      loopback_ = std::make_unique<LoopbackLink>(99, host_settings);
      thread_ = std::thread([this] { simulator_.run(loopback_->device_endpoint(), stop_); });
    }
  }
  ~SimulatedRig() {
    stop_ = true;
    if (loopback_) loopback_->restore();
    thread_.join();
  }
  SimulatedRig(const SimulatedRig&) = delete;
  SimulatedRig& operator=(const SimulatedRig&) = delete;

  Transport& host() { return loopback_ ? loopback_->host() : *host_; }
  DeviceServer& simulator() { return simulator_; }
  LoopbackLink* loopback() { return loopback_.get(); }
  LinkKind kind() const { return kind_; }

 private:
  LinkKind kind_;
  DeviceServer simulator_;
  std::unique_ptr<DeviceEndpoint> endpoint_;
  std::unique_ptr<Transport> host_;
  std::unique_ptr<LoopbackLink> loopback_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace rheo::daq::spider8::testing
