#include "daq/transport/device_endpoint.hpp"

#include <poll.h>

#include <charconv>
#include <stdexcept>

#include "daq/transport/detail/asio.hpp"
#include "daq/transport/detail/tcp_impl.hpp"
#include "daq/transport/pty.hpp"
#include "daq/transport/tcp_transport.hpp"

namespace rheo::daq {

namespace {

namespace asio = boost::asio;
using asio::ip::tcp;

class PtyEndpoint final : public DeviceEndpoint {
 public:
  std::string address() const override { return master_.slave_path(); }
  std::unique_ptr<Transport> accept(std::chrono::milliseconds) override {
    return std::make_unique<detail::TransportRef>(master_);
  }

 private:
  PtyMaster master_;
};

class TcpEndpoint final : public DeviceEndpoint {
 public:
  TcpEndpoint(const std::string& host, unsigned short port) : acceptor_(io_) {
    boost::system::error_code ec;
    const tcp::endpoint where(asio::ip::make_address(host, ec), port);
    if (ec) throw LinkError("bad listen address '" + host + "': " + ec.message());
    acceptor_.open(where.protocol(), ec);
    if (!ec) acceptor_.set_option(tcp::acceptor::reuse_address(true), ec);
    if (!ec) acceptor_.bind(where, ec);
    if (!ec) acceptor_.listen(1, ec);
    if (ec) throw LinkError("cannot listen on " + host + ":" + std::to_string(port) + ": " + ec.message());
    host_ = host;
  }
  std::string address() const override {
    return "tcp:" + host_ + ":" + std::to_string(acceptor_.local_endpoint().port());
  }
  std::unique_ptr<Transport> accept(std::chrono::milliseconds timeout) override {
    pollfd p{acceptor_.native_handle(), POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return nullptr;
    auto impl = std::make_unique<TcpTransport::Impl>();
    boost::system::error_code ec;
    acceptor_.accept(impl->socket, ec);
    if (ec) return nullptr;
    impl->socket.set_option(tcp::no_delay(true), ec);
    const auto peer = impl->socket.remote_endpoint(ec);
    return std::make_unique<TcpTransport>(
        std::move(impl), ec ? std::string("?") : peer.address().to_string() + ":" + std::to_string(peer.port()));
  }

 private:
  asio::io_context io_;
  tcp::acceptor acceptor_;
  std::string host_;
};

unsigned short parse_port(std::string_view text, std::string_view link) {
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || value > 65535)
    throw std::invalid_argument("link '" + std::string(link) + "': expected a TCP port 0..65535, got '" +
                                std::string(text) + "'");
  return static_cast<unsigned short>(value);
}

}  // namespace

std::unique_ptr<DeviceEndpoint> open_device_endpoint(std::string_view link) {
  if (link == "pty") return std::make_unique<PtyEndpoint>();
  if (link.starts_with("tcp:")) {
    const auto rest = link.substr(4);
    const auto colon = rest.rfind(':');
    if (colon == std::string_view::npos) return std::make_unique<TcpEndpoint>("127.0.0.1", parse_port(rest, link));
    return std::make_unique<TcpEndpoint>(std::string(rest.substr(0, colon)), parse_port(rest.substr(colon + 1), link));
  }
  throw std::invalid_argument("link '" + std::string(link) + "': expected 'pty', 'tcp:PORT' or 'tcp:HOST:PORT'");
}

}  // namespace rheo::daq
