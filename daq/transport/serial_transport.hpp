#pragma once
// A serial port through Boost.Asio: a real UART (/dev/ttyS0, /dev/ttyUSB0) or the slave side of a
// pty, which is opened exactly like a serial device. Asio opens the port in raw mode (no echo, no
// line editing, no CR/LF translation) and applies baud, parity, data and stop bits. Baud rates
// that have no termios constant (the SPIDER8's 76800) are set through termios2/BOTHER.
//
// A pty slave (a simulator's end, e.g. `rheo serve lenze`) is recognised by its device number and
// accepts any character format: a pty carries bytes, not a format. Baud and parity are kept in
// its termios, where the simulator reads them (PtyMaster::peer_settings); the data bits stay 8
// (Linux refuses anything else on a pty; 7-bit characters travel unchanged in 8-bit bytes). Each
// transport says so once through log_link_note().
#include <memory>
#include <string>

#include "daq/transport/transport.hpp"

namespace rheo::daq {

class SerialTransport final : public Transport {
 public:
  // Throws LinkError naming the device when it cannot be opened or configured.
  SerialTransport(std::string device_path, const SerialSettings& settings);
  ~SerialTransport() override;

  void write(std::span<const std::uint8_t> bytes) override;
  using Transport::write;
  std::size_t read_some(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override;
  void configure(const SerialSettings& settings) override;
  SerialSettings settings() const override { return settings_; }
  void discard_input() override;
  void reopen() override;
  void close() override;
  std::string describe() const override;
  std::uint64_t line_errors() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string device_path_;
  SerialSettings settings_;
  bool pty_ = false;
  bool pty_noted_ = false;
};

// True when `fd` is the slave side of a pty (Unix98 /dev/pts/N or a legacy /dev/ttyp*).
bool is_pty_slave(int fd);

}  // namespace rheo::daq
