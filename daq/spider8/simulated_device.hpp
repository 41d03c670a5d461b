#pragma once
// The state machine of a simulated SPIDER8: one command line in, the reply bytes out, with the
// time passed in (no clock, no I/O of its own), so it can be driven byte-exactly in tests. The
// DeviceServer (device_server.hpp) puts it behind a link. Same codec as the driver (protocol.hpp).
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daq/spider8/assumptions.hpp"
#include "daq/spider8/protocol.hpp"
#include "daq/spider8/signal_source.hpp"
#include "daq/transport/transport.hpp"

namespace rheo::daq::spider8 {

struct SimulatorOptions {
  std::string identity = "HBM,Spider8-55/01,F00197,P24";
  // AID? types of channels 0-9: the reference's example (§6).
  std::vector<int> modules{5051, 5051, 5052, 5052, 5053, 5054, 5050, 5050, 5055, 5056};
  unsigned stored_baud = 9600;          // BDR saved in EEPROM
  Parity stored_parity = Parity::even;  // BDP saved in EEPROM
  std::uint64_t seed = 1;
  double noise_digits = 0;  // standard deviation of the added noise, in digits
  double time_scale = 1;    // simulated seconds per wall-clock second (tests run faster)
  Assumptions assumptions;
};

class SimulatedDevice {
 public:
  using Clock = std::chrono::steady_clock;

  SimulatedDevice(SimulatorOptions options, std::shared_ptr<SignalSource> signals);

  struct Outcome {
    std::vector<std::uint8_t> reply;          // empty: no reply (DCL, empty line)
    std::optional<SerialSettings> switch_to;  // after BDR/BDP: the new format, once the reply is out
  };
  // One command line (without LF). `parity_error`: the line arrived with a parity error.
  Outcome handle(std::string_view line, bool parity_error, Clock::time_point now);
  // Produces the rows due by `now` (called often by the simulator; handle() calls it too).
  void advance(Clock::time_point now);

  // Power cycle: reset state, acquisition and settings lost, the stored baud and parity kept.
  void power_on();
  // Overrun now, as if the host had stopped reading (fault injection).
  void force_overrun();

  // The format the device is talking at; accepts_baud() says whether a host's baud is understood.
  SerialSettings line_settings() const;
  bool accepts_baud(unsigned host_baud) const;
  void adopt_baud(unsigned host_baud);

  std::uint64_t rows_produced() const { return total_rows_; }  // since the simulator started
  std::uint64_t overruns() const { return overruns_; }
  bool in_reset_state() const { return pending_ == code::reset_state; }

 private:
  struct ChannelState {
    int act = 0;  // ACT mode (6200-6203)
    int mode = asa_mode::full_bridge;
    int range = 700;
    std::int32_t tare_digits = 0;
  };

  std::vector<std::uint8_t> text(const std::string& s) const { return {s.begin(), s.end()}; }
  std::vector<std::uint8_t> refuse(int why);
  std::vector<std::uint8_t> setup_reply(int code_or_zero);
  struct CommandHandler;
  Outcome dispatch(const Command& cmd, Clock::time_point now);
  // One handler per command (the table in dispatch()).
  Outcome on_idn(const Command& cmd, Clock::time_point now);
  Outcome on_aid(const Command& cmd, Clock::time_point now);
  Outcome on_act(const Command& cmd, Clock::time_point now);
  Outcome on_asa(const Command& cmd, Clock::time_point now);
  Outcome on_icr(const Command& cmd, Clock::time_point now);
  Outcome on_asf(const Command& cmd, Clock::time_point now);
  Outcome on_tar(const Command& cmd, Clock::time_point now);
  Outcome on_tav(const Command& cmd, Clock::time_point now);
  Outcome on_msv(const Command& cmd, Clock::time_point now);
  Outcome on_omb(const Command& cmd, Clock::time_point now);
  Outcome on_stp(const Command& cmd, Clock::time_point now);
  Outcome on_cct(const Command& cmd, Clock::time_point now);
  Outcome on_fmb(const Command& cmd, Clock::time_point now);
  Outcome on_bdr(const Command& cmd, Clock::time_point now);
  Outcome on_bdp(const Command& cmd, Clock::time_point now);
  Outcome on_dcl(const Command& cmd, Clock::time_point now);
  std::vector<int> active_channels() const;
  std::int16_t sample(int channel, std::uint64_t index);
  double rate_hz() const;
  void discard_unread();
  void start_settling(Clock::time_point now);
  int module_at(int channel) const;

  SimulatorOptions options_;
  std::shared_ptr<SignalSource> signals_;

  int pending_ = code::reset_state;  // EST? reads and clears it
  unsigned line_baud_ = 9600;
  bool baud_fixed_ = false;  // after the first understood command the power-on baud is settled
  Parity parity_ = Parity::even;
  std::map<int, ChannelState> channels_;
  int icr_ = 6315;
  Filter filter_ = Filter::mean;
  int cutoff_ = 957;

  // Acquisition.
  int status_ = 0;
  bool running_ = false;
  long target_rows_ = 0;  // 0 = continuous
  Clock::time_point started_at_{};
  std::uint64_t produced_ = 0;
  std::vector<int> acquiring_;  // active channels when MSV started
  std::deque<std::vector<std::int16_t>> ring_;
  std::deque<std::vector<std::int16_t>> last_read_;  // for OMB-k re-reads
  Clock::time_point settled_at_{};
  std::uint64_t overruns_ = 0;
  std::uint64_t total_rows_ = 0;
};

}  // namespace rheo::daq::spider8
