#pragma once
#include "daq/transport/detail/asio.hpp"
#include "daq/transport/tcp_transport.hpp"

namespace rheo::daq {

struct TcpTransport::Impl {
  boost::asio::io_context io;
  boost::asio::ip::tcp::socket socket{io};
};

}  // namespace rheo::daq
