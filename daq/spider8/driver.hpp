#pragma once
// The SPIDER8 as the rest of rheo sees it: a session on a Transport, configured from a rig
// profile, streaming sample blocks whose time base is the amplifier's own sample clock
// (sample index / rate = time since the start of the acquisition).
//
//   Driver amp(*transport, DriverConfig::from_profile(profile), [](const DriverEvent& e) { ... });
//   amp.start_session();   // EST?, parity fallback, BDR to the operating baud
//   amp.configure();       // ACT/ASA/ICR/ASF, checked against what the device reports (AID?)
//   amp.tare();            // optional: TAR, and TAV? so a reset device can get its tare back
//   amp.start();           // MSV0,1,6100,1
//   for (;;) { SampleBlock b = amp.read(); ... }
//   amp.stop();
//
// Faults: a garbled reply is dropped and the command retried (a garbled measurement block is
// re-read with OMB-k, so nothing is lost); timeouts are retried a bounded number of times; a lost
// link is reopened, the session restarted, the device reconfigured and the acquisition resumed,
// and whatever could not be recovered is reported as a gap event. An overrun of the device buffer
// is reported as an event, never hidden.
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "daq/spider8/assumptions.hpp"
#include "daq/spider8/protocol.hpp"
#include "daq/transport/transport.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::daq::spider8 {

// The device refused a command; what() reads "SPIDER8 refused 'ASA4,352,700': wrong parameter
// value (EST? 10005)".
class Refused : public std::runtime_error {
 public:
  Refused(std::string command, int code);
  Refused(std::string command, int code, const std::string& context);
  int code() const { return code_; }
  const std::string& command() const { return command_; }
  std::string meaning() const { return describe_code(code_); }

 private:
  std::string command_;
  int code_;
};

// No usable reply after every retry, or the link could not be brought back.
class NoReply : public LinkError {
 public:
  using LinkError::LinkError;
};

// A transducer's linear calibration (profile::Channel): physical = nominal_value *
// (mV/V - zero_mV_per_V) / sensitivity_mV_per_V.
struct Calibration {
  std::string role;  // "normal_force"
  std::string unit;  // "N", "mm"
  double nominal_value = 0;
  double sensitivity_mV_per_V = 1;
  double zero_mV_per_V = 0;

  double physical(double mV_per_V) const { return nominal_value * (mV_per_V - zero_mV_per_V) / sensitivity_mV_per_V; }
};

struct ChannelConfig {
  int channel = 0;
  std::string bridge = "full";
  double range_mV_per_V = 3;
  std::optional<Calibration> calibration;
};

struct DriverConfig {
  std::vector<ChannelConfig> channels;  // any order; blocks list them in ascending channel order
  double sample_rate_hz = 50;
  std::string filter = "bessel";
  double cutoff_hz = 5;  // 0 = no filter (mean filter only)
  SerialSettings power_on{9600, 8, Parity::even, 1};
  unsigned operating_baud = 9600;                // BDR after EST? when it differs from power_on.baud
  std::chrono::milliseconds reply_timeout{500};  // plus the line time of the expected reply
  unsigned retries = 3;                          // per command, after the first try
  unsigned reconnect_attempts = 20;
  std::chrono::milliseconds reconnect_wait{200};
  // How much data one MSV?/OMB? cycle waits for: blocks of about this many seconds of samples
  // (bounded by the 3000 values of one OMB?), so polling costs little of the link.
  double poll_period_s = 0.2;
  // Skip the check that channels x rate fits the link: a burst faster than the link drains the
  // device buffer until it overruns (bench/spider8_throughput --rate uses it to measure the link).
  bool allow_rate_above_link = false;
  // Called from the driver's thread at least every `while_waiting_interval` while it waits on the
  // device (replies, retries, a reconnect), so that the host keeps its other links alive: the run
  // engine feeds the drive's communication watchdog with it, which a lost amplifier link would
  // otherwise outlast (a reconnect takes seconds; the watchdog is about one). Must not throw.
  std::function<void()> while_waiting;
  // Device seconds per wall-clock second: 1 for a real SPIDER8. A simulated one running faster
  // (a dry run at 50x) must say so, or the samples lost in a gap, which the host can only
  // estimate from the time that passed, are under-counted.
  double device_clock_scale = 1;
  std::chrono::milliseconds while_waiting_interval{200};
  Assumptions assumptions;

  // Channels, rate, filter and link of the rig's amplifier, with each channel's calibration.
  static DriverConfig from_profile(const profile::RigProfile& rig);
};

struct SampleBlock {
  std::uint64_t first_sample = 0;  // index of row 0 on the run's sample clock
  double rate_hz = 0;
  std::vector<int> channels;  // ascending
  std::size_t rows = 0;
  // Row-major, rows x channels.size(): raw digits as the device sent them, the electrical value,
  // and the physical value through the channel's calibration (NaN without one).
  std::vector<std::int16_t> raw;
  std::vector<double> mV_per_V;
  std::vector<double> physical;
  std::vector<std::string> units;  // per channel: the calibration's unit, or "mV/V"
  // Rows still in the device after this block when its MSV? was sent, and when that was (host
  // clock, taken before the query so that "now" estimated from it is never early).
  std::uint64_t rows_waiting = 0;
  std::chrono::steady_clock::time_point counted_at{};

  double time_s(std::size_t row) const { return static_cast<double>(first_sample + row) / rate_hz; }
  std::size_t at(std::size_t row, std::size_t channel_position) const {
    return row * channels.size() + channel_position;
  }
};

struct DriverEvent {
  enum class Kind {
    warning,  // a command was carried out with a warning (10021 filter moved, 10022 tare)
    resync,   // garbage or a corrupted reply was dropped and the command repeated
    reread,   // a corrupted measurement block was read again (OMB-k): nothing lost
    link_lost,
    link_restored,
    gap,      // samples that could not be recovered: [at_sample, at_sample + lost_samples)
    overrun,  // the device buffer overflowed: samples were lost in the device
  };
  Kind kind = Kind::warning;
  std::uint64_t at_sample = 0;
  std::uint64_t lost_samples = 0;  // for gap/overrun: estimated from the elapsed time at `rate`
  // For gap/overrun: the run sample index at which the restarted acquisition's sample 0 lies.
  std::uint64_t resumed_at = 0;
  std::string message;
};
std::string_view to_string(DriverEvent::Kind kind);

struct DriverStats {
  std::uint64_t commands = 0;
  std::uint64_t retries = 0;
  std::uint64_t resyncs = 0;
  std::uint64_t rereads = 0;
  std::uint64_t reconnects = 0;
  std::uint64_t bytes_received = 0;
  std::uint64_t rows = 0;
};

class Driver {
 public:
  using EventSink = std::function<void(const DriverEvent&)>;

  // The transport is opened at `config.power_on` settings by start_session().
  Driver(Transport& transport, DriverConfig config, EventSink on_event = {});

  // EST? (switching to no parity if the device answers 10001), then BDR to the operating baud.
  // Returns the identity (IDN?). Throws NoReply when nothing answers, Refused if refused.
  Identity start_session();
  Identity identify();
  std::vector<std::pair<int, int>> modules();  // AID?
  // Checks the request against the modules and the link (one CapabilityError listing every
  // problem), then ACT100,6200, ASA and ACT per channel, ICR, ASF.
  void configure();
  // TAR, then TAV? per channel: the tare values are put back (TAV) if the device resets.
  void tare();
  void start();
  // Waits for and returns the next block of at least one row.
  SampleBlock read();
  void stop();

  const DriverConfig& config() const { return config_; }
  const std::vector<DriverEvent>& events() const { return events_; }
  const DriverStats& stats() const { return stats_; }
  // Sample index the next block will start at.
  std::uint64_t next_sample() const { return next_sample_; }

 private:
  using Clock = std::chrono::steady_clock;

  std::string transact(const std::string& command);  // a text reply, retried
  std::string transact(const std::string& command, unsigned retries);
  void setup(const std::string& command);  // "0" or a warning, else Refused
  int read_error_code(const std::string& after_command);
  std::optional<std::string> receive_line(Clock::time_point deadline);
  void send(const std::string& command);
  void drain(std::chrono::milliseconds quiet);
  std::chrono::milliseconds reply_time(std::size_t reply_bytes) const;
  void emit(DriverEvent::Kind kind, std::string message, std::uint64_t lost = 0);
  // read_some for at most `wait`, in slices of while_waiting_interval with the hook between them.
  std::size_t read_waiting(std::uint8_t* buffer, std::size_t size, std::chrono::milliseconds wait);
  void sleep_waiting(std::chrono::duration<double> duration);
  void call_while_waiting();

  // EST? in every format the device may be talking (formats_to_try), then BDR to the operating
  // baud; true when the device is in its reset state (settings lost).
  bool establish();
  std::vector<SerialSettings> formats_to_try() const;
  std::optional<int> first_answer_to_est(const std::vector<SerialSettings>& formats);  // the pending code
  void switch_to_operating_baud();
  void apply_configuration();
  void restore_tare();
  void start_acquisition();
  void recover_link(const std::string& why, bool device_reset = false);
  void restart_after_loss(DriverEvent::Kind kind, const std::string& why);

  enum class BlockOutcome { ok, refused, reread, unknown };
  // OMB? for `rows`: the block, or what became of it (refused, damaged and re-read, unknown).
  BlockOutcome read_rows(long rows, SampleBlock& block);
  // Collects the reply to an OMB? into pending_ until it is complete, refused ("?") or late;
  // true when line noise ahead of it was dropped.
  bool receive_block_bytes(std::size_t expected, Clock::time_point deadline);
  BlockOutcome block_refused(long rows);
  BlockOutcome reread_damaged_block(long rows, const std::string& problem, bool parity_clean);
  SampleBlock make_block(const std::vector<std::int16_t>& values, std::size_t rows);

  Transport& link_;
  DriverConfig config_;
  EventSink on_event_;
  std::vector<ChannelConfig> ordered_;  // ascending channel
  std::vector<DriverEvent> events_;
  DriverStats stats_;
  std::vector<std::uint8_t> pending_;  // bytes received and not yet consumed

  bool configured_ = false;
  bool streaming_ = false;
  bool omb_in_flight_ = false;
  unsigned refused_polls_ = 0;  // MSV? refused in a row  // an OMB? went out and its block has not been accounted for
  std::vector<std::pair<int, long>> tare_digits_;  // from TAV? after tare()
  std::uint64_t next_sample_ = 0;
  Clock::time_point segment_started_{};     // when the device's current acquisition started
  std::uint64_t segment_first_sample_ = 0;  // run index of that acquisition's sample 0
  Clock::time_point last_while_waiting_{};
  std::string last_unknown_block_;  // why the last block could not be read, for the gap event
};

}  // namespace rheo::daq::spider8
