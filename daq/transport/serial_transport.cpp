#include "daq/transport/serial_transport.hpp"

#include <linux/serial.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <termios.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "daq/transport/detail/asio.hpp"
#include "daq/transport/detail/asio_timed.hpp"
#include "daq/transport/detail/custom_baud.hpp"

namespace rheo::daq {

namespace asio = boost::asio;

struct SerialTransport::Impl {
  asio::io_context io;
  asio::serial_port port{io};
};

namespace {

void apply(asio::serial_port& port, const SerialSettings& s, const std::string& device, bool pty) {
  using base = asio::serial_port_base;
  boost::system::error_code ec;
  port.set_option(base::baud_rate(s.baud), ec);
  if (ec) {
    // Asio knows only the rates with a termios constant; 76800 has none on Linux.
    if (int err = detail::set_custom_baud(port.native_handle(), s.baud); err != 0)
      throw LinkError(device + ": cannot set " + std::to_string(s.baud) +
                      " baud: " + std::system_category().message(err));
  }
  const auto parity = s.parity == Parity::none   ? base::parity::none
                      : s.parity == Parity::even ? base::parity::even
                                                 : base::parity::odd;
  if (s.data_bits < 5 || s.data_bits > 8)
    throw LinkError(device + ": data bits must be 5..8, got " + std::to_string(s.data_bits));
  if (s.stop_bits != 1 && s.stop_bits != 2)
    throw LinkError(device + ": stop bits must be 1 or 2, got " + std::to_string(s.stop_bits));
  // Parity through termios directly: Asio's parity option fails with EINVAL on a pty the second
  // time (the pty driver clears PARENB behind its back), and it leaves INPCK set for "none".
  termios tio{};
  if (::tcgetattr(port.native_handle(), &tio) != 0)
    throw LinkError(device + ": cannot read the line settings: " + std::system_category().message(errno));
  if (parity == base::parity::none) {
    tio.c_iflag |= IGNPAR;
    tio.c_iflag &= ~static_cast<tcflag_t>(INPCK | PARMRK);
    tio.c_cflag &= ~static_cast<tcflag_t>(PARENB | PARODD);
  } else {
    tio.c_iflag &= ~static_cast<tcflag_t>(IGNPAR | PARMRK);
    tio.c_iflag |= INPCK;
    tio.c_cflag |= PARENB;
    if (parity == base::parity::odd)
      tio.c_cflag |= PARODD;
    else
      tio.c_cflag &= ~static_cast<tcflag_t>(PARODD);
  }
  if (::tcsetattr(port.native_handle(), TCSANOW, &tio) != 0) {
    // glibc reports EINVAL when PARENB did not take; a pty never takes it but keeps the input
    // flags, which is all a pty can carry.
    const int err = errno;
    termios now{};
    const bool iflags_took = err == EINVAL && ::tcgetattr(port.native_handle(), &now) == 0 &&
                             (now.c_iflag & (INPCK | IGNPAR)) == (tio.c_iflag & (INPCK | IGNPAR));
    if (!iflags_took) throw LinkError(device + ": cannot set parity: " + std::system_category().message(err));
  }
  // A pty has no UART: Linux forces CS8 on it (drivers/tty/pty.c, pty_set_termios) and glibc's
  // tcsetattr reports EINVAL when the CSIZE asked for did not take. A 7-bit character travels
  // unchanged in an 8-bit byte, so on a pty the line stays at 8 data bits whatever the profile says.
  port.set_option(base::character_size(pty ? 8u : s.data_bits), ec);
  if (!ec) port.set_option(base::stop_bits(s.stop_bits == 1 ? base::stop_bits::one : base::stop_bits::two), ec);
  if (!ec) port.set_option(base::flow_control(base::flow_control::none), ec);
  if (ec) throw LinkError(device + ": cannot set " + to_string(s) + ": " + ec.message());
}

}  // namespace

bool is_pty_slave(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISCHR(st.st_mode)) return false;
  // Linux's device numbers (Documentation/admin-guide/devices.txt): Unix98 pty slaves
  // (/dev/pts/N) are majors 136-143, the legacy BSD slaves (/dev/ttyp*) major 3.
  const unsigned m = ::major(st.st_rdev);
  return (m >= 136 && m <= 143) || m == 3;
}

SerialTransport::SerialTransport(std::string device_path, const SerialSettings& settings)
    : impl_(std::make_unique<Impl>()), device_path_(std::move(device_path)), settings_(settings) {
  reopen();
}

SerialTransport::~SerialTransport() = default;

void SerialTransport::write(std::span<const std::uint8_t> bytes) {
  if (!impl_->port.is_open()) throw LinkError(describe() + ": not open");
  boost::system::error_code ec;
  asio::write(impl_->port, asio::buffer(bytes.data(), bytes.size()), ec);
  if (ec) throw LinkError(describe() + ": write failed: " + ec.message());
}

std::size_t SerialTransport::read_some(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) {
  if (!impl_->port.is_open()) throw LinkError(describe() + ": not open");
  return detail::timed_read_some(impl_->io, impl_->port, buffer, timeout, describe());
}

void SerialTransport::configure(const SerialSettings& settings) {
  apply(impl_->port, settings, device_path_, pty_);
  settings_ = settings;
}

void SerialTransport::discard_input() {
  if (impl_->port.is_open()) ::tcflush(impl_->port.native_handle(), TCIFLUSH);
}

void SerialTransport::reopen() {
  close();
  boost::system::error_code ec;
  impl_->port.open(device_path_, ec);
  if (ec) throw LinkError("cannot open serial port " + device_path_ + ": " + ec.message());
  pty_ = is_pty_slave(impl_->port.native_handle());
  if (pty_ && !pty_noted_) {
    pty_noted_ = true;
    log_link_note(device_path_ + " is a pty: it carries bytes, not a character format; " + to_string(settings_) +
                  " is accepted as asked" +
                  (settings_.data_bits != 8
                       ? " (its " + std::to_string(settings_.data_bits) + "-bit characters travel in 8-bit bytes)"
                       : "") +
                  (settings_.parity != Parity::none ? ", parity only as the input flags a simulator can read" : ""));
  }
  apply(impl_->port, settings_, device_path_, pty_);
  discard_input();
}

void SerialTransport::close() {
  boost::system::error_code ignored;
  if (impl_->port.is_open()) impl_->port.close(ignored);
}

std::uint64_t SerialTransport::line_errors() const {
  if (!impl_->port.is_open()) return 0;
  serial_icounter_struct counts{};
  // ptys and some USB adapters do not count: 0.
  if (::ioctl(impl_->port.native_handle(), TIOCGICOUNT, &counts) != 0) return 0;
  return static_cast<std::uint64_t>(counts.parity) + static_cast<std::uint64_t>(counts.frame) +
         static_cast<std::uint64_t>(counts.overrun) + static_cast<std::uint64_t>(counts.buf_overrun);
}

std::string SerialTransport::describe() const {
  return (pty_ ? "pty:" : "serial:") + device_path_ + "@" + to_string(settings_);
}

}  // namespace rheo::daq
