#include "daq/lenze/device_server.hpp"

#include <array>
#include <memory>
#include <thread>

namespace rheo::daq::lenze {
namespace {
std::string state_key(const SimulatedDriveState& s) {
  return std::to_string(s.controller_enable) + std::to_string(s.running) + std::to_string(s.tripped) + s.fault_name +
         std::to_string(s.monitoring);
}
}  // namespace

void DeviceServer::run(DeviceEndpoint& endpoint, const std::atomic<bool>& stop) {
  SimulatedDrive& drive = drive_;
  const ServerOptions& options = options_;
  auto start = std::chrono::steady_clock::now();
  auto now_s = [&] {
    return options.time_scale * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::unique_ptr<Transport> stream;
  std::array<std::uint8_t, 256> buffer{};
  std::string reported = state_key(drive.state());
  auto report = [&] {
    std::string key = state_key(drive.state());
    if (key == reported) return;
    reported = key;
    if (options.on_status) options.on_status(drive.status_line());
  };
  if (options.on_status) options.on_status(drive.status_line());
  while (!stop.load()) {
    if (!stream) {
      stream = endpoint.accept(std::chrono::milliseconds(20));
      drive.advance_to(now_s());
      report();
      continue;
    }
    try {
      std::size_t n = stream->read_some(buffer, std::chrono::milliseconds(5));
      Bytes reply = drive.receive(std::span(buffer.data(), n), now_s());
      if (!reply.empty()) {
        std::this_thread::sleep_for(options.reply_delay);
        stream->write(reply);
      }
    } catch (const LinkError&) {
      stream.reset();  // the host went away: wait for the next one
    }
    report();
  }
  drive.advance_to(now_s());
  if (options.on_status) options.on_status(drive.status_line());
}

}  // namespace rheo::daq::lenze
