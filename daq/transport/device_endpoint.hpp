#pragma once
// What a simulator serves on. `rheo serve <device> --link pty` allocates a pty and prints the slave
// path; `--link tcp:PORT` listens on 127.0.0.1:PORT (0 = any free port) and prints "tcp:HOST:PORT".
// Either string is what the host passes to open_transport() / `--port`.
//
//   auto endpoint = open_device_endpoint("pty");
//   std::cout << endpoint->address() << std::endl;
//   while (running)
//     if (auto stream = endpoint->accept(100ms)) serve(*stream);  // until LinkError: next client
#include <chrono>
#include <memory>
#include <string>
#include <string_view>

#include "daq/transport/transport.hpp"

namespace rheo::daq {

class DeviceEndpoint {
 public:
  virtual ~DeviceEndpoint() = default;
  // The address a host opens: "/dev/pts/5" or "tcp:127.0.0.1:4001".
  virtual std::string address() const = 0;
  // Waits up to `timeout` for a host; returns the device side of the link, or nullptr. A pty is
  // always "connected" (the host may open and close the slave at will), so it returns at once.
  virtual std::unique_ptr<Transport> accept(std::chrono::milliseconds timeout) = 0;
};

// "pty", "tcp:PORT" or "tcp:HOST:PORT". Throws std::invalid_argument for anything else and
// LinkError when the pty or the port cannot be had.
std::unique_ptr<DeviceEndpoint> open_device_endpoint(std::string_view link);

namespace detail {
// A non-owning Transport forwarding to another (a pty master or a loopback end handed out more
// than once).
class TransportRef final : public Transport {
 public:
  explicit TransportRef(Transport& target) : target_(target) {}
  void write(std::span<const std::uint8_t> bytes) override { target_.write(bytes); }
  using Transport::write;
  std::size_t read_some(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override {
    return target_.read_some(buffer, timeout);
  }
  void configure(const SerialSettings& settings) override { target_.configure(settings); }
  SerialSettings settings() const override { return target_.settings(); }
  void discard_input() override { target_.discard_input(); }
  void reopen() override { target_.reopen(); }
  void close() override {}
  std::string describe() const override { return target_.describe(); }
  std::optional<SerialSettings> peer_settings() const override { return target_.peer_settings(); }
  std::uint64_t line_errors() const override { return target_.line_errors(); }

 private:
  Transport& target_;
};
}  // namespace detail

}  // namespace rheo::daq
