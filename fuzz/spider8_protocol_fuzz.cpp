// libFuzzer target for the SPIDER8 codec: arbitrary bytes as a host command line (the simulator's
// parser), as device replies (line framing and every reply parser), and as a measurement block
// (counted framing), with round-trip invariants that abort on a wrong value.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string_view>

#include "daq/spider8/protocol.hpp"

namespace s8 = rheo::daq::spider8;

namespace {

void parse_replies(std::string_view text) {
  try {
    (void)s8::parse_setup_reply(text);
  } catch (const s8::ProtocolError&) {
  }
  try {
    (void)s8::parse_numbers(text);
  } catch (const s8::ProtocolError&) {
  }
  try {
    (void)s8::parse_msv_status(text);
  } catch (const s8::ProtocolError&) {
  }
  try {
    (void)s8::parse_aid(text);
  } catch (const s8::ProtocolError&) {
  }
  try {
    (void)s8::parse_identity(text);
  } catch (const s8::ProtocolError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  if (auto cmd = s8::parse_command(text)) {
    if (cmd->name.size() != 3) std::abort();
    for (std::size_t i = 0; i < cmd->params.size() + 1; ++i) (void)cmd->integer(i);
  }

  // Line framing over the whole stream, as the driver consumes it.
  std::span<const std::uint8_t> rest = bytes;
  while (!rest.empty()) {
    const auto frame = s8::take_line(rest, 64);
    if (frame.framing == s8::Framing::incomplete) break;
    if (frame.consumed == 0 || frame.consumed > rest.size()) std::abort();
    if (frame.framing == s8::Framing::complete) parse_replies(frame.text);
    rest = rest.subspan(frame.consumed);
  }

  // Block framing: the first byte says how many values to expect.
  if (size > 0) {
    const std::size_t values = data[0] % 64;
    const auto frame = s8::take_block(bytes.subspan(1), values);
    if (frame.framing == s8::Framing::complete) {
      if (frame.consumed != 2 * values + 4 || frame.values.size() != values) std::abort();
      const auto again = s8::reply::block(frame.values);
      if (!std::equal(again.begin(), again.end(), bytes.begin() + 1)) std::abort();
    }
    if (frame.framing == s8::Framing::malformed && frame.consumed == 0) std::abort();
  }
  return 0;
}
