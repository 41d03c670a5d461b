#pragma once
// Synchronous reads with a deadline on top of Asio's asynchronous operations: start the
// operation, run the io_context for at most the timeout, cancel what has not completed.
#include <chrono>
#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "daq/transport/detail/asio.hpp"
#include "daq/transport/transport.hpp"

namespace rheo::daq::detail {

template <class Stream>
std::size_t timed_read_some(boost::asio::io_context& io, Stream& stream, std::span<std::uint8_t> buffer,
                            std::chrono::milliseconds timeout, const std::string& what) {
  if (buffer.empty()) return 0;
  std::optional<boost::system::error_code> outcome;
  std::size_t received = 0;
  stream.async_read_some(boost::asio::buffer(buffer.data(), buffer.size()),
                         [&](const boost::system::error_code& ec, std::size_t n) {
                           outcome = ec;
                           received = n;
                         });
  io.restart();
  io.run_for(timeout);
  if (!outcome) {
    boost::system::error_code ignored;
    stream.cancel(ignored);
    io.restart();
    io.run();
  }
  if (!outcome || *outcome == boost::asio::error::operation_aborted) return received;
  if (*outcome) throw LinkError(what + ": read failed: " + outcome->message());
  return received;
}

}  // namespace rheo::daq::detail
