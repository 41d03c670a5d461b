#pragma once
// What the run engine asks of a measuring amplifier, whatever its model: a session, a
// configuration from the rig profile, and blocks of samples on the amplifier's own sample clock
// (sample index / rate = time since the acquisition started), each with what happened on the
// link while it was read. daq/spider8/amplifier.hpp puts the SPIDER8 driver behind it; a second
// amplifier model is a new folder with its own adapter, not an engine edit.
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rheo::daq {

// Something the amplifier's driver met and handled; the engine records each as an event
// "amplifier_<kind>".
struct AmplifierIncident {
  enum class Kind {
    warning,  // a command was carried out with a warning
    resync,   // garbage or a corrupted reply was dropped and the command repeated
    reread,   // a corrupted block was read again: nothing lost
    link_lost,
    link_restored,
    gap,      // samples that could not be recovered: [at_sample, at_sample + lost_samples)
    overrun,  // the device buffer overflowed: samples were lost in the device
  };
  Kind kind = Kind::warning;
  std::string message;
  std::uint64_t at_sample = 0;
  std::uint64_t lost_samples = 0;
};
// "warning", "resync", "reread", "link_lost", "link_restored", "gap", "overrun".
std::string_view to_string(AmplifierIncident::Kind kind);

struct AmplifierBlock {
  std::uint64_t first_sample = 0;  // index of row 0 on the run's sample clock
  double rate_hz = 0;
  std::vector<int> channels;  // amplifier channel numbers, one column each
  std::size_t rows = 0;
  // Row-major, rows x channels.size(): the digits as the device sent them, and the physical value
  // through the channel's calibration.
  std::vector<std::int32_t> raw;
  std::vector<double> physical;
  // What happened since the previous block (or since the session started, for the first).
  std::vector<AmplifierIncident> incidents;
  // The rows the device still held beyond this block when it was last asked, and when it was asked
  // (host clock): a reader that falls behind learns from them where the device's sample clock is
  // now (first_sample + rows + backlog_rows, plus the time since), so that the engine files what it
  // does (a new setpoint, a phase) under the sample index at which it happened, not under the old
  // block it happens to be reading. Without `counted_at` the engine takes the block's end as "now".
  std::uint64_t backlog_rows = 0;
  std::optional<std::chrono::steady_clock::time_point> counted_at;

  double time_s(std::size_t row) const { return static_cast<double>(first_sample + row) / rate_hz; }
  std::size_t at(std::size_t row, std::size_t channel_position) const {
    return row * channels.size() + channel_position;
  }
  // The column of an amplifier channel; throws std::runtime_error when the block has none.
  std::size_t position_of(int channel) const;
};

class Amplifier {
 public:
  virtual ~Amplifier() = default;
  // Opens the session and returns the device's identity as it reports it.
  virtual std::string start_session() = 0;
  // Sets up the channels, rate and filter the driver was configured with (from the rig profile).
  virtual void configure() = 0;
  virtual void start() = 0;
  // Waits for the next block of at least one row. Throws when the device is lost for good.
  virtual AmplifierBlock read() = 0;
  virtual void stop() = 0;
  // Called at least every few hundred ms while the driver waits on the device (a reply, a
  // reconnect that takes seconds), so that the host keeps its other links alive. Must not throw.
  virtual void while_waiting(std::function<void()> hook) = 0;
};

}  // namespace rheo::daq
