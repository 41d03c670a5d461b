#include "daq/transport/transport.hpp"

#include <atomic>
#include <charconv>
#include <cstdio>

#include "daq/transport/serial_transport.hpp"
#include "daq/transport/tcp_transport.hpp"

namespace rheo::daq {

unsigned bits_per_character(const SerialSettings& s) {
  return 1 + s.data_bits + (s.parity == Parity::none ? 0u : 1u) + s.stop_bits;
}

double characters_per_second(const SerialSettings& s) {
  return static_cast<double>(s.baud) / static_cast<double>(bits_per_character(s));
}

std::string to_string(const SerialSettings& s) {
  const char parity = s.parity == Parity::none ? 'N' : s.parity == Parity::even ? 'E' : 'O';
  return std::to_string(s.baud) + "-" + std::to_string(s.data_bits) + parity + std::to_string(s.stop_bits);
}

SerialSettings serial_settings(const profile::SerialLink& link) {
  SerialSettings s;
  s.baud = link.baud;
  s.data_bits = link.data_bits;
  s.parity = link.parity == profile::Parity::none   ? Parity::none
             : link.parity == profile::Parity::even ? Parity::even
                                                    : Parity::odd;
  s.stop_bits = link.stop_bits;
  return s;
}

namespace {
std::atomic<LinkNoteSink> link_note_sink{nullptr};
}  // namespace

void set_link_note_sink(LinkNoteSink sink) { link_note_sink.store(sink); }

void log_link_note(const std::string& note) {
  if (const LinkNoteSink sink = link_note_sink.load()) return sink(note);
  std::fprintf(stderr, "rheo: %s\n", note.c_str());
}

std::unique_ptr<Transport> open_transport(const std::string& endpoint, const SerialSettings& settings) {
  std::string_view name = endpoint;
  if (name.starts_with("tcp:")) {
    const auto rest = name.substr(4);
    const auto colon = rest.rfind(':');
    unsigned port = 0;
    const auto digits = colon == std::string_view::npos ? std::string_view{} : rest.substr(colon + 1);
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
    if (colon == std::string_view::npos || colon == 0 || ec != std::errc{} || end != digits.data() + digits.size() ||
        port == 0 || port > 65535)
      throw LinkError("endpoint '" + endpoint + "': expected tcp:HOST:PORT with a port 1..65535");
    return std::make_unique<TcpTransport>(std::string(rest.substr(0, colon)), static_cast<unsigned short>(port),
                                          settings);
  }
  if (name.starts_with("serial:")) name.remove_prefix(7);
  if (name.starts_with("pty:")) name.remove_prefix(4);
  if (name.empty()) throw LinkError("endpoint is empty: expected a device path or tcp:HOST:PORT");
  return std::make_unique<SerialTransport>(std::string(name), settings);
}

}  // namespace rheo::daq
