#pragma once
// The byte-stream seam under every driver. A driver gets a Transport and never learns whether it
// is a real serial port, a TCP connection to a serial-device server, a pty to a simulator, or the
// fault-injecting loopback of the tests. Simulators get the device side of the same seam from a
// DeviceEndpoint (device_endpoint.hpp).
//
// Which file holds what:
//   serial_transport.hpp  Boost.Asio serial port; also opens a pty slave like a serial device
//   tcp_transport.hpp     TCP client to a serial-device server (and the server side's stream)
//   pty.hpp               pty pair for simulators: master side, slave path for the driver
//   loopback.hpp          in-process pair of ends with fault injection (drop, delay, duplicate,
//                         corrupt, forced timeouts, disconnect)
//   paced_transport.hpp   decorator that paces writes to the configured baud rate
//   device_endpoint.hpp   what a simulator serves on: `--link pty` or `--link tcp:PORT`
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include "profile/rig_profile.hpp"

namespace rheo::daq {

enum class Parity { none, even, odd };

struct SerialSettings {
  unsigned baud = 9600;
  unsigned data_bits = 8;
  Parity parity = Parity::even;
  unsigned stop_bits = 1;

  friend bool operator==(const SerialSettings&, const SerialSettings&) = default;
};

// Bits on the wire per character: start bit + data bits + parity bit + stop bits (UART framing;
// 11 at 8E1, 10 at 8N1).
unsigned bits_per_character(const SerialSettings& settings);
// Characters per second the line can carry at most.
double characters_per_second(const SerialSettings& settings);
// "9600-8E1".
std::string to_string(const SerialSettings& settings);
SerialSettings serial_settings(const profile::SerialLink& link);

// The link is gone (device unplugged, peer closed, I/O error). Drivers may reopen().
class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Transport {
 public:
  virtual ~Transport() = default;

  // Writes all bytes or throws LinkError.
  virtual void write(std::span<const std::uint8_t> bytes) = 0;
  // Waits up to `timeout` for at least one byte; returns how many were read (0 = timed out).
  // Throws LinkError when the link is gone.
  virtual std::size_t read_some(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) = 0;
  // Changes the character format (baud switch after SPIDER8 BDR). Links without a UART (TCP)
  // accept and record it.
  virtual void configure(const SerialSettings& settings) = 0;
  virtual SerialSettings settings() const = 0;
  // Throws away whatever has arrived and not been read.
  virtual void discard_input() = 0;
  // Closes and opens the same endpoint again (after a lost link). Throws LinkError if it cannot.
  virtual void reopen() = 0;
  virtual void close() = 0;
  // "serial:/dev/ttyUSB0@9600-8E1", "tcp:127.0.0.1:4001", "pty:/dev/pts/5".
  virtual std::string describe() const = 0;
  // Device side only: the character format the host end is using, when the link can tell (a pty
  // shares one termios between its two sides; the loopback knows both ends). A simulator uses it
  // to answer a host at the wrong parity or baud the way a real UART would. nullopt = unknown.
  virtual std::optional<SerialSettings> peer_settings() const { return std::nullopt; }
  // Characters received with a parity or framing error, or lost to an overrun, since the link was
  // opened, as the UART counts them (Linux TIOCGICOUNT; the loopback counts the bytes it dropped,
  // and those it corrupted on a link with parity). A driver compares the count before and after a reply to reject a
  // corrupted one. Links that cannot tell return 0.
  virtual std::uint64_t line_errors() const { return 0; }

  void write(std::string_view text) {
    write(std::span{reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
  }
};

// Where a transport says something worth one line of log (a pty accepting a character format it
// cannot carry). Default: "rheo: <note>" on standard error. Tests and GUIs may redirect it;
// nullptr restores the default.
using LinkNoteSink = void (*)(const std::string& note);
void set_link_note_sink(LinkNoteSink sink);
void log_link_note(const std::string& note);

// Opens an endpoint by name: "tcp:HOST:PORT" for a serial-device server; anything else
// ("/dev/ttyS0", "/dev/pts/5", optionally prefixed "serial:") is a device path, opened as a
// serial port with `settings`.
std::unique_ptr<Transport> open_transport(const std::string& endpoint, const SerialSettings& settings);

}  // namespace rheo::daq
