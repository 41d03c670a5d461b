#pragma once
// The simulated drive under arbitrary host bytes, shared by the libFuzzer target and the test
// that replays fuzz/regressions/lenze_sim/: whatever arrives, the drive answers only with
// well-formed LECOM replies, at most one per telegram, and its state stays physical.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>

#include "daq/lenze/simulated_device.hpp"

namespace rheo::fuzz {

inline void check_lenze_simulator(const std::uint8_t* data, std::size_t size) {
  using namespace rheo::daq::lenze;
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::logic_error(what);
  };
  SimulatorOptions options;
  options.watchdog_ms = 200;
  SimulatedDrive drive(options, CodeTable{});
  drive.set_load(std::make_shared<ConstantLoad>(2.0));
  double now_s = 0;
  std::size_t at = 0;
  while (at < size) {
    // Each chunk: one byte of header (length and time gap), then up to 32 bytes of line.
    std::uint8_t header = data[at++];
    std::size_t length = std::min<std::size_t>(header & 0x1Fu, size - at);
    now_s += 0.01 * (header >> 5);
    Bytes reply = drive.receive(std::span(data + at, length), now_s);
    at += length;
    ReplyDecoder decoder;
    std::size_t used_total = 0;
    while (used_total < reply.size()) {
      std::size_t used = 0;
      auto status = decoder.feed(std::span(reply).subspan(used_total), &used);
      require(status == ReplyDecoder::Status::complete, "the simulator sent a malformed or partial reply");
      used_total += used;
      decoder.reset();
    }
    SimulatedDriveState s = drive.state();
    require(std::isfinite(s.output_hz) && std::isfinite(s.cell_rpm) && std::isfinite(s.current_A), "non-finite state");
    require(std::abs(s.output_hz) <= 650.0 + 1e-9, "output frequency beyond any C0011");
    require(!(s.running && s.tripped), "running while tripped");
  }
}

}  // namespace rheo::fuzz
