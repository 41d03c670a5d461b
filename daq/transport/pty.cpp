#include "daq/transport/pty.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "daq/transport/detail/custom_baud.hpp"

namespace rheo::daq {

namespace {

void make_raw(int fd) {
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) return;
  ::cfmakeraw(&tio);
  ::tcsetattr(fd, TCSANOW, &tio);
}

// std::strerror shares one buffer between threads; the error category's message does not.
std::string errno_text() { return std::system_category().message(errno); }

}  // namespace

PtyMaster::PtyMaster() {
  master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master_fd_ < 0) throw LinkError("cannot allocate a pty: " + errno_text());
  if (::grantpt(master_fd_) != 0 || ::unlockpt(master_fd_) != 0) {
    const auto why = errno_text();
    ::close(master_fd_);
    throw LinkError("cannot unlock the pty: " + why);
  }
  char name[128];
  if (::ptsname_r(master_fd_, name, sizeof name) != 0) {
    const auto why = errno_text();
    ::close(master_fd_);
    throw LinkError("cannot name the pty slave: " + why);
  }
  slave_path_ = name;
  slave_keepalive_fd_ = ::open(name, O_RDWR | O_NOCTTY);
  if (slave_keepalive_fd_ >= 0) make_raw(slave_keepalive_fd_);
  make_raw(master_fd_);
  ::fcntl(master_fd_, F_SETFL, ::fcntl(master_fd_, F_GETFL) | O_NONBLOCK);
}

PtyMaster::~PtyMaster() { close(); }

void PtyMaster::write(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    if (master_fd_ < 0) throw LinkError(describe() + ": closed");
    const auto n = ::write(master_fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) throw LinkError(describe() + ": write failed: " + errno_text());
    pollfd p{master_fd_, POLLOUT, 0};
    ::poll(&p, 1, 100);
  }
}

std::size_t PtyMaster::read_some(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) {
  if (master_fd_ < 0) throw LinkError(describe() + ": closed");
  pollfd p{master_fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready <= 0) return 0;
  const auto n = ::read(master_fd_, buffer.data(), buffer.size());
  if (n > 0) return static_cast<std::size_t>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  throw LinkError(describe() + ": read failed: " + (n == 0 ? std::string("end of file") : errno_text()));
}

void PtyMaster::discard_input() {
  if (master_fd_ >= 0) ::tcflush(master_fd_, TCIFLUSH);
}

void PtyMaster::close() {
  if (slave_keepalive_fd_ >= 0) ::close(slave_keepalive_fd_);
  if (master_fd_ >= 0) ::close(master_fd_);
  slave_keepalive_fd_ = master_fd_ = -1;
}

std::optional<SerialSettings> PtyMaster::peer_settings() const {
  if (slave_keepalive_fd_ < 0) return std::nullopt;
  termios tio{};
  if (::tcgetattr(slave_keepalive_fd_, &tio) != 0) return std::nullopt;
  SerialSettings s;
  s.baud = detail::get_baud(slave_keepalive_fd_);
  switch (tio.c_cflag & CSIZE) {
    case CS5:
      s.data_bits = 5;
      break;
    case CS6:
      s.data_bits = 6;
      break;
    case CS7:
      s.data_bits = 7;
      break;
    default:
      s.data_bits = 8;
      break;
  }
  // Linux clears PARENB on a pty (drivers/tty/pty.c, pty_set_termios), but keeps the input
  // flags: a host that asked for parity checks it on input (INPCK) and does not ignore parity
  // errors (IGNPAR, which Asio sets for "no parity" without clearing INPCK).
  const bool parity = (tio.c_cflag & PARENB) != 0 || ((tio.c_iflag & INPCK) != 0 && (tio.c_iflag & IGNPAR) == 0);
  s.parity = !parity ? Parity::none : (tio.c_cflag & PARODD) ? Parity::odd : Parity::even;
  s.stop_bits = (tio.c_cflag & CSTOPB) ? 2 : 1;
  return s;
}

}  // namespace rheo::daq
