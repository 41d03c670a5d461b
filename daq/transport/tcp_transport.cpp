#include "daq/transport/tcp_transport.hpp"

#include <optional>

#include "daq/transport/detail/asio_timed.hpp"
#include "daq/transport/detail/tcp_impl.hpp"

namespace rheo::daq {

namespace asio = boost::asio;
using asio::ip::tcp;

TcpTransport::TcpTransport(std::string host, unsigned short port, const SerialSettings& settings,
                           std::chrono::milliseconds connect_timeout)
    : impl_(std::make_unique<Impl>()),
      host_(std::move(host)),
      port_(port),
      settings_(settings),
      connect_timeout_(connect_timeout) {
  reopen();
}

TcpTransport::TcpTransport(std::unique_ptr<Impl> accepted, std::string peer)
    : impl_(std::move(accepted)), host_(std::move(peer)), accepted_(true) {}

TcpTransport::~TcpTransport() = default;

void TcpTransport::write(std::span<const std::uint8_t> bytes) {
  if (!impl_->socket.is_open()) throw LinkError(describe() + ": not connected");
  boost::system::error_code ec;
  asio::write(impl_->socket, asio::buffer(bytes.data(), bytes.size()), ec);
  if (ec) throw LinkError(describe() + ": write failed: " + ec.message());
}

std::size_t TcpTransport::read_some(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) {
  if (!impl_->socket.is_open()) throw LinkError(describe() + ": not connected");
  return detail::timed_read_some(impl_->io, impl_->socket, buffer, timeout, describe());
}

void TcpTransport::discard_input() {
  if (!impl_->socket.is_open()) return;
  std::uint8_t scratch[512];
  boost::system::error_code ec;
  while (impl_->socket.available(ec) > 0 && !ec) impl_->socket.read_some(asio::buffer(scratch), ec);
}

void TcpTransport::reopen() {
  if (accepted_) throw LinkError(describe() + ": the device side of a TCP link cannot reconnect");
  close();
  tcp::resolver resolver(impl_->io);
  boost::system::error_code ec;
  const auto endpoints = resolver.resolve(host_, std::to_string(port_), ec);
  if (ec) throw LinkError("cannot resolve " + host_ + ": " + ec.message());
  std::optional<boost::system::error_code> outcome;
  asio::async_connect(impl_->socket, endpoints,
                      [&](const boost::system::error_code& e, const tcp::endpoint&) { outcome = e; });
  impl_->io.restart();
  impl_->io.run_for(connect_timeout_);
  if (!outcome) {
    boost::system::error_code ignored;
    impl_->socket.close(ignored);
    impl_->io.restart();
    impl_->io.run();
    throw LinkError("cannot connect to " + host_ + ":" + std::to_string(port_) + ": timed out");
  }
  if (*outcome) throw LinkError("cannot connect to " + host_ + ":" + std::to_string(port_) + ": " + outcome->message());
  impl_->socket.set_option(tcp::no_delay(true), ec);
}

void TcpTransport::close() {
  boost::system::error_code ignored;
  if (impl_->socket.is_open()) {
    impl_->socket.shutdown(tcp::socket::shutdown_both, ignored);
    impl_->socket.close(ignored);
  }
}

std::string TcpTransport::describe() const {
  if (accepted_) return "tcp-peer:" + host_;
  return "tcp:" + host_ + ":" + std::to_string(port_);
}

}  // namespace rheo::daq
