#pragma once
// A simulated drive served on a pty or on the fault-injecting loopback, with the host end ready for
// a Driver: the bench the driver and safety tests share.
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "daq/lenze/device_server.hpp"
#include "daq/lenze/driver.hpp"
#include "daq/lenze/simulated_device.hpp"
#include "daq/transport/device_endpoint.hpp"
#include "daq/transport/loopback.hpp"

namespace lenze_test {

using namespace rheo::daq::lenze;

enum class LinkKind { pty, loopback };

inline const char* name(LinkKind k) { return k == LinkKind::pty ? "pty" : "loopback"; }

// The default profile's motor: 4-pole, 90 rpm rated slip at 1.7 N m, i = 5, C0011 = 60 Hz.
inline SimulatorOptions sim_options(bool compensates) {
  SimulatorOptions o;
  o.address = 1;
  o.settings.max_frequency_hz = 60;
  o.settings.accel_time_s = 0.3;
  o.settings.decel_time_s = 0.3;
  o.settings.slip_compensation_pct = compensates ? 100 : 0;
  o.watchdog_ms = 400;
  return o;
}

inline DriverConfig driver_options(bool compensates) {
  DriverConfig o;
  o.address = 1;
  o.reply_timeout = std::chrono::milliseconds(100);
  o.retries = 2;
  o.pole_pairs = 2;
  o.gear_ratio = 5;
  o.rated_slip_rpm = 90;
  o.max_frequency_hz = 60;
  o.drive_compensates_slip = compensates;
  return o;
}

// Cell torque that loads the motor to `fraction` of its rated torque through i = 5, eta_G = 0.9.
inline double cell_torque_for(double fraction) { return fraction * 1.7 * 5 * 0.9; }

struct Bench {
  SimulatedDrive drive;
  std::atomic<bool> stop{false};
  std::unique_ptr<rheo::daq::DeviceEndpoint> pty;
  std::unique_ptr<rheo::daq::LoopbackLink> loop;
  std::unique_ptr<rheo::daq::Transport> host_owned;
  rheo::daq::Transport* host = nullptr;
  std::thread server;

  Bench(LinkKind kind, SimulatorOptions options) : drive(options, CodeTable{}) {
    rheo::daq::DeviceEndpoint* endpoint = nullptr;
    if (kind == LinkKind::pty) {
      pty = rheo::daq::open_device_endpoint("pty");
      endpoint = pty.get();
      // 8E1: the pty slave refuses 7 data bits through the serial transport (EINVAL).
      host_owned =
          rheo::daq::open_transport(pty->address(), rheo::daq::SerialSettings{9600, 8, rheo::daq::Parity::even, 1});
      host = host_owned.get();
    } else {
      loop = std::make_unique<rheo::daq::LoopbackLink>(7);
      endpoint = &loop->device_endpoint();
      host = &loop->host();
    }
    ServerOptions serve;
    serve.reply_delay = std::chrono::milliseconds(1);
    server = std::thread([this, endpoint, serve] { DeviceServer(drive, serve).run(*endpoint, stop); });
  }
  ~Bench() {
    stop = true;
    server.join();
  }
  Bench(const Bench&) = delete;
  Bench& operator=(const Bench&) = delete;
};

inline void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

}  // namespace lenze_test
