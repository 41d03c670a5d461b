#include "daq/spider8/simulated_device.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "daq/spider8/capabilities.hpp"

namespace rheo::daq::spider8 {

namespace {

// SplitMix64: the noise of sample k on channel c depends only on (seed, c, k), never on timing.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double gaussian(std::uint64_t seed, int channel, std::uint64_t index) {
  const auto a = mix(seed ^ mix(static_cast<std::uint64_t>(channel) * 1000003ull + mix(index)));
  const auto b = mix(a);
  const double u1 = (static_cast<double>(a >> 11) + 1.0) / 9007199254740993.0;
  const double u2 = static_cast<double>(b >> 11) / 9007199254740992.0;
  // Box-Muller transform.
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

bool is_act_mode(long m) { return (m >= act_mode::passive && m <= act_mode::measure_and_tare) || m == 0 || m == 1; }

template <class D>
std::chrono::steady_clock::duration scaled(D d, double time_scale) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(std::chrono::duration<double>(d).count() / time_scale));
}

}  // namespace

SimulatedDevice::SimulatedDevice(SimulatorOptions options, std::shared_ptr<SignalSource> signals)
    : options_(std::move(options)), signals_(std::move(signals)) {
  power_on();
}

void SimulatedDevice::power_on() {
  pending_ = code::reset_state;
  line_baud_ = 9600;
  baud_fixed_ = false;
  parity_ = options_.stored_parity;
  channels_.clear();
  for (int ch = 0; ch < channels_per_device; ++ch) {
    ChannelState s;
    // Channels 8/9 are passive by default, the analog ones measure and tare [CMD ACT].
    s.act = ch < 8 ? act_mode::measure_and_tare : act_mode::passive;
    channels_[ch] = s;
  }
  icr_ = 6315;
  filter_ = Filter::mean;
  cutoff_ = 957;
  running_ = false;
  status_ = 0;
  ring_.clear();
  last_read_.clear();
  produced_ = 0;
}

SerialSettings SimulatedDevice::line_settings() const { return {line_baud_, 8, parity_, 1}; }

bool SimulatedDevice::accepts_baud(unsigned host_baud) const {
  if (host_baud == 0 || host_baud == line_baud_) return true;
  // §9.5: after power-on 9600 always works, and (assumed) the stored rate does too.
  return !baud_fixed_ && (host_baud == 9600 || (options_.assumptions.stored_baud_answers_after_power_on &&
                                                host_baud == options_.stored_baud));
}

void SimulatedDevice::adopt_baud(unsigned host_baud) {
  if (host_baud != 0 && accepts_baud(host_baud)) line_baud_ = host_baud;
  baud_fixed_ = true;
}

int SimulatedDevice::module_at(int channel) const {
  if (channel < 0 || channel >= static_cast<int>(options_.modules.size())) return 5050;
  return options_.modules[static_cast<std::size_t>(channel)];
}

double SimulatedDevice::rate_hz() const { return icr_rate_hz(icr_).value_or(1200); }

std::vector<int> SimulatedDevice::active_channels() const {
  std::vector<int> out;
  for (const auto& [ch, s] : channels_)
    if (s.act == act_mode::measure || s.act == act_mode::measure_and_tare) out.push_back(ch);
  return out;
}

std::vector<std::uint8_t> SimulatedDevice::refuse(int why) {
  pending_ = why;
  return text(reply::refused());
}

std::vector<std::uint8_t> SimulatedDevice::setup_reply(int c) { return text(c == 0 ? reply::ok() : reply::number(c)); }

void SimulatedDevice::discard_unread() {
  ring_.clear();
  last_read_.clear();
}

void SimulatedDevice::start_settling(Clock::time_point now) {
  settled_at_ = now + scaled(options_.assumptions.settling, options_.time_scale);
}

std::int16_t SimulatedDevice::sample(int channel, std::uint64_t index) {
  const auto& s = channels_[channel];
  const double range = bridge_range_mV_per_V(s.range).value_or(3);
  double digits = signals_->mV_per_V(channel, index, rate_hz()) / range * full_scale_digits;
  if (options_.noise_digits > 0) digits += options_.noise_digits * gaussian(options_.seed, channel, index);
  const bool tared = s.act == act_mode::tare || s.act == act_mode::measure_and_tare;
  if (tared) digits -= s.tare_digits;
  const double clip = options_.assumptions.overload_clip_digits;
  if (std::abs(digits) > clip) {
    // §9.1 (assumed): clipped, and EST? reports the overload.
    if (pending_ == 0) pending_ = code::overload;
    digits = std::copysign(clip, digits);
  }
  return static_cast<std::int16_t>(std::lround(digits));
}

void SimulatedDevice::advance(Clock::time_point now) {
  if (!running_ || now < started_at_) return;
  const double elapsed_s = std::chrono::duration<double>(now - started_at_).count() * options_.time_scale;
  auto due = static_cast<std::uint64_t>(elapsed_s * rate_hz());
  if (target_rows_ > 0) due = std::min<std::uint64_t>(due, static_cast<std::uint64_t>(target_rows_));
  while (produced_ < due) {
    if (ring_.size() >= options_.assumptions.ring_rows) {
      force_overrun();
      return;
    }
    std::vector<std::int16_t> row;
    row.reserve(acquiring_.size());
    for (int ch : acquiring_) row.push_back(sample(ch, produced_));
    ring_.push_back(std::move(row));
    ++produced_;
    ++total_rows_;
  }
  if (target_rows_ > 0 && produced_ >= static_cast<std::uint64_t>(target_rows_)) {
    running_ = false;
    status_ = 6;
  }
}

void SimulatedDevice::force_overrun() {
  // §9.3 (assumed): MSV? status 5, EST? 10011, acquisition ends.
  running_ = false;
  status_ = options_.assumptions.overrun_msv_status;
  pending_ = options_.assumptions.overrun_error_code;
  ++overruns_;
}

SimulatedDevice::Outcome SimulatedDevice::handle(std::string_view line, bool parity_error, Clock::time_point now) {
  advance(now);
  const auto cmd = parse_command(line);
  if (parity_error) {
    // [ITOM]: EST? at the wrong parity answers 10001; anything else is refused.
    if (cmd && cmd->name == "EST" && cmd->query) return {text(reply::number(code::parity)), {}};
    return {refuse(code::parity), {}};
  }
  if (!cmd) {
    if (line.find_first_not_of(" \r\t") == std::string_view::npos) return {};  // empty line: nothing to do
    return {refuse(code::unknown_command), {}};
  }
  if (cmd->name == "EST" && cmd->query) {
    const int c = pending_;
    pending_ = 0;
    return {text(reply::number(c)), {}};
  }
  // §9.4 (assumed): in the reset state everything but EST? is refused, 10000 stays pending.
  if (pending_ == code::reset_state && options_.assumptions.reset_state_refuses_other_commands)
    return {text(reply::refused()), {}};
  return dispatch(*cmd, now);
}

// The commands the simulated device knows: a name, the form it answers (a query "XXX?", a setting
// "XXX...", or either) and its handler. Anything else, or a known name in a form it does not take,
// is refused as an unknown command (EST? 10003), as the device does.
struct SimulatedDevice::CommandHandler {
  enum class Form { query, set, any };
  std::string_view name;
  Form form;
  Outcome (SimulatedDevice::*handle)(const Command&, Clock::time_point);

  bool takes(const Command& cmd) const {
    return cmd.name == name && (form == Form::any || (form == Form::query) == cmd.query);
  }
};

SimulatedDevice::Outcome SimulatedDevice::dispatch(const Command& cmd, Clock::time_point now) {
  using Form = CommandHandler::Form;
  static constexpr CommandHandler handlers[] = {
      {"IDN", Form::query, &SimulatedDevice::on_idn}, {"AID", Form::query, &SimulatedDevice::on_aid},
      {"ACT", Form::any, &SimulatedDevice::on_act},   {"ASA", Form::any, &SimulatedDevice::on_asa},
      {"ICR", Form::any, &SimulatedDevice::on_icr},   {"ASF", Form::any, &SimulatedDevice::on_asf},
      {"TAR", Form::any, &SimulatedDevice::on_tar},   {"TAV", Form::any, &SimulatedDevice::on_tav},
      {"MSV", Form::any, &SimulatedDevice::on_msv},   {"OMB", Form::any, &SimulatedDevice::on_omb},
      {"STP", Form::set, &SimulatedDevice::on_stp},   {"CCT", Form::query, &SimulatedDevice::on_cct},
      {"FMB", Form::set, &SimulatedDevice::on_fmb},   {"BDR", Form::any, &SimulatedDevice::on_bdr},
      {"BDP", Form::set, &SimulatedDevice::on_bdp},   {"DCL", Form::any, &SimulatedDevice::on_dcl},
  };
  for (const auto& h : handlers)
    if (h.takes(cmd)) return (this->*h.handle)(cmd, now);
  return {refuse(code::unknown_command), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_idn(const Command& cmd, Clock::time_point) {
  const long device = cmd.integer(0).value_or(0);
  if (device != 0 && device != 100) return {refuse(code::parameter_value), {}};
  return {text(reply::quoted(options_.identity)), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_aid(const Command& cmd, Clock::time_point) {
  if (cmd.params.empty()) {
    std::vector<long> pairs;
    for (int ch = 0; ch < channels_per_device; ++ch) {
      pairs.push_back(ch);
      pairs.push_back(module_at(ch));
    }
    return {text(reply::numbers(pairs)), {}};
  }
  const auto ch = cmd.integer(0);
  if (!ch || *ch < 0 || *ch >= channels_per_device) return {refuse(code::channel_selection), {}};
  return {text(reply::number(module_at(static_cast<int>(*ch)))), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_act(const Command& cmd, Clock::time_point) {
  if (cmd.query) {
    const auto ch = cmd.integer(0);
    if (!ch || !channels_.contains(static_cast<int>(*ch))) return {refuse(code::channel_selection), {}};
    return {text(reply::number(channels_[static_cast<int>(*ch)].act)), {}};
  }
  if (cmd.params.size() != 2) return {refuse(code::parameter_count), {}};
  const auto ch = cmd.integer(0);
  const auto mode = cmd.integer(1);
  if (!mode || !is_act_mode(*mode)) return {refuse(code::parameter_value), {}};
  if (!ch || (*ch != all_channels && !channels_.contains(static_cast<int>(*ch))))
    return {refuse(code::channel_selection), {}};
  if (running_) return {refuse(code::measuring), {}};
  const auto apply = [&](ChannelState& s) {
    if (*mode == 0)
      s.act = (s.act == act_mode::measure_and_tare || s.act == act_mode::tare) ? act_mode::tare : act_mode::passive;
    else if (*mode == 1)
      s.act = (s.act == act_mode::measure_and_tare || s.act == act_mode::tare) ? act_mode::measure_and_tare
                                                                               : act_mode::measure;
    else
      s.act = static_cast<int>(*mode);
  };
  if (*ch == all_channels)
    for (auto& [c, s] : channels_) apply(s);
  else
    apply(channels_[static_cast<int>(*ch)]);
  discard_unread();
  return {setup_reply(0), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_asa(const Command& cmd, Clock::time_point now) {
  const auto ch = cmd.integer(0);
  if (!ch || *ch < 0 || *ch > 7) return {refuse(code::channel_selection), {}};
  auto& s = channels_[static_cast<int>(*ch)];
  if (cmd.query) return {text(reply::numbers(std::vector<long>{s.mode, s.range})), {}};
  if (cmd.params.size() != 3) return {refuse(code::parameter_count), {}};
  const auto mode = cmd.integer(1);
  const auto range = cmd.integer(2);
  if (!mode || !range ||
      !asa_allowed(module_at(static_cast<int>(*ch)), static_cast<int>(*mode), static_cast<int>(*range)))
    return {refuse(code::parameter_value), {}};
  if (running_) return {refuse(code::measuring), {}};
  if (s.range != *range) s.tare_digits = 0;  // a tare value loses its meaning when the range changes [CMD]
  s.mode = static_cast<int>(*mode);
  s.range = static_cast<int>(*range);
  discard_unread();
  start_settling(now);
  return {setup_reply(0), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_icr(const Command& cmd, Clock::time_point) {
  if (cmd.query) return {text(reply::number(icr_)), {}};
  const auto c = cmd.integer(0);
  if (!c || !icr_rate_hz(static_cast<int>(*c))) return {refuse(code::parameter_value), {}};
  if (running_) return {refuse(code::measuring), {}};
  icr_ = static_cast<int>(*c);
  // ICR moves an invalid fc to the nearest allowed one and warns (§4; §9.6: we send 10021).
  if (filter_ == Filter::mean && cutoff_ == no_filter_cutoff) return {setup_reply(0), {}};
  const auto allowed = allowed_cutoffs_hz(rate_hz());
  const double fc = cutoff_hz(cutoff_).value_or(0);
  if (std::find(allowed.begin(), allowed.end(), fc) != allowed.end()) return {setup_reply(0), {}};
  const auto nearest = std::min_element(allowed.begin(), allowed.end(), [&](double a, double b) {
    return std::abs(std::log(a / fc)) < std::abs(std::log(b / fc));
  });
  cutoff_ = cutoff_code(*nearest).value_or(cutoff_);
  return {setup_reply(options_.assumptions.simulated_filter_moved_code), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_asf(const Command& cmd, Clock::time_point) {
  if (cmd.query) return {text(reply::numbers(std::vector<long>{static_cast<int>(filter_), cutoff_})), {}};
  const auto ch = cmd.integer(0);
  const auto fc = cmd.integer(1);
  if (!ch || *ch < 140 || *ch > 142 || !fc) return {refuse(code::parameter_value), {}};
  if (running_) return {refuse(code::measuring), {}};
  if (!(*ch == 140 && *fc == no_filter_cutoff)) {
    const auto hz = cutoff_hz(static_cast<int>(*fc));
    const auto allowed = allowed_cutoffs_hz(rate_hz());
    if (!hz || std::find(allowed.begin(), allowed.end(), *hz) == allowed.end())
      return {refuse(code::filter_frequency), {}};
  }
  filter_ = static_cast<Filter>(*ch);
  cutoff_ = static_cast<int>(*fc);
  return {setup_reply(0), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_tar(const Command& cmd, Clock::time_point) {
  if (cmd.query) {
    std::vector<std::int16_t> values;
    for (int ch : active_channels()) values.push_back(static_cast<std::int16_t>(channels_[ch].tare_digits));
    return {reply::block(values), {}};
  }
  if (running_) return {refuse(code::measuring), {}};
  // TAR measures a short while at the current rate before replying (§7; §9.7: ~10 samples).
  const auto duration = std::min(2.0, options_.assumptions.tare_samples / rate_hz()) / options_.time_scale;
  std::this_thread::sleep_for(std::chrono::duration<double>(duration));
  bool outside = false;
  for (auto& [ch, s] : channels_) {
    if (ch > 7 || (s.act != act_mode::tare && s.act != act_mode::measure_and_tare)) continue;
    s.tare_digits = 0;
    double sum = 0;
    for (unsigned k = 0; k < options_.assumptions.tare_samples; ++k) sum += sample(ch, produced_ + k);
    const auto tare = std::lround(sum / std::max(1u, options_.assumptions.tare_samples));
    if (std::abs(tare) > 26000)
      outside = true;
    else
      s.tare_digits = static_cast<std::int32_t>(tare);
  }
  discard_unread();
  return {setup_reply(outside ? code::tare_failed : 0), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_tav(const Command& cmd, Clock::time_point) {
  const auto ch = cmd.integer(0);
  if (!ch || *ch < 0 || *ch > 7) return {refuse(code::channel_selection), {}};
  auto& s = channels_[static_cast<int>(*ch)];
  if (cmd.query) return {text(reply::number(s.tare_digits)), {}};
  const auto v = cmd.integer(1);
  if (!v || std::abs(*v) > 26000) return {refuse(code::parameter_value), {}};
  s.tare_digits = static_cast<std::int32_t>(*v);
  discard_unread();
  return {setup_reply(0), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_msv(const Command& cmd, Clock::time_point now) {
  if (cmd.query) {
    if (running_ && now < started_at_) return {text(reply::numbers(std::vector<long>{1, 0, 0})), {}};
    const long rows = static_cast<long>(std::min<std::size_t>(ring_.size(), 30000));
    return {text(reply::numbers(std::vector<long>{status_, rows, 0})), {}};
  }
  if (cmd.params.size() != 4) return {refuse(code::parameter_count), {}};
  const auto n = cmd.integer(0), pre = cmd.integer(1), trig = cmd.integer(2), cyc = cmd.integer(3);
  if (!n || *n < 0 || *n > 2000000000 || !pre || *pre < 1 || *pre > 500 || (*n > 0 && *pre > *n) || !cyc)
    return {refuse(code::parameter_value), {}};
  if (!trig || *trig != trigger_now) return {refuse(code::trigger), {}};
  if (running_) return {refuse(code::measuring), {}};
  acquiring_ = active_channels();
  if (acquiring_.empty()) return {refuse(code::channel_selection), {}};
  discard_unread();
  running_ = true;
  status_ = 4;
  target_rows_ = *n;
  produced_ = 0;
  started_at_ = std::max(now, settled_at_);
  return {setup_reply(0), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_omb(const Command& cmd, Clock::time_point) {
  const auto n = cmd.integer(0);
  if (!cmd.query) {
    // OMB<off>: move the read pointer; negative re-reads what the last OMB? delivered.
    if (!n || std::abs(*n) > 3000) return {refuse(code::parameter_value), {}};
    if (*n < 0) {
      if (static_cast<std::size_t>(-*n) > last_read_.size()) return {refuse(code::omb), {}};
      for (long i = 0; i < -*n; ++i) {
        ring_.push_front(std::move(last_read_.back()));
        last_read_.pop_back();
      }
    } else {
      for (long i = 0; i < *n && !ring_.empty(); ++i) ring_.pop_front();
    }
    return {setup_reply(0), {}};
  }
  if (!n || *n < 0 || *n > 3000) return {refuse(code::parameter_value), {}};
  if (acquiring_.empty()) return {refuse(code::omb), {}};
  std::vector<std::int16_t> values;
  if (*n == 0) {
    if (!ring_.empty()) values = ring_.back();
  } else {
    // §9.2 (assumed): only the stored rows come back. FMB0: what was read stays re-readable.
    last_read_.clear();
    const auto rows = std::min<std::size_t>(static_cast<std::size_t>(*n), ring_.size());
    for (std::size_t i = 0; i < rows; ++i) {
      values.insert(values.end(), ring_.front().begin(), ring_.front().end());
      last_read_.push_back(std::move(ring_.front()));
      ring_.pop_front();
    }
  }
  return {reply::block(values), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_stp(const Command&, Clock::time_point) {
  if (running_) status_ = 5;
  running_ = false;
  return {setup_reply(0), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_cct(const Command& cmd, Clock::time_point) {
  const auto which = cmd.integer(0);
  long count = 0;
  for (const auto& [ch, s] : channels_) {
    if (which == 6210 && (s.act == act_mode::measure || s.act == act_mode::measure_and_tare)) ++count;
    if (which == 6211 && (s.act == act_mode::tare || s.act == act_mode::measure_and_tare)) ++count;
  }
  if (which != 6210 && which != 6211) return {refuse(code::parameter_value), {}};
  return {text(reply::number(count)), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_fmb(const Command& cmd, Clock::time_point) {
  const auto m = cmd.integer(0);
  if (!m || (*m != 0 && *m != 1)) return {refuse(code::parameter_value), {}};
  return {setup_reply(0), {}};
}

SimulatedDevice::Outcome SimulatedDevice::on_bdr(const Command& cmd, Clock::time_point) {
  if (cmd.query) {
    const auto& codes = options_.assumptions.bdr_codes;
    const auto it = codes.find(options_.stored_baud);
    return {text(reply::number(it == codes.end() ? 1408 : it->second)), {}};
  }
  const auto c = cmd.integer(0);
  unsigned baud = 0;
  for (const auto& [b, k] : options_.assumptions.bdr_codes)
    if (c && k == *c) baud = b;
  if (baud == 0) return {refuse(code::parameter_value), {}};
  // The reply goes out at the old rate; the new one is saved and the device resets [CMD BDR].
  Outcome out{setup_reply(0), SerialSettings{baud, 8, parity_, 1}};
  options_.stored_baud = baud;
  power_on();
  line_baud_ = baud;
  baud_fixed_ = true;
  return out;
}

SimulatedDevice::Outcome SimulatedDevice::on_bdp(const Command& cmd, Clock::time_point) {
  const auto c = cmd.integer(0);
  if (!c || (*c != 1350 && *c != 1351)) return {refuse(code::parameter_value), {}};
  const auto parity = *c == 1351 ? Parity::even : Parity::none;
  Outcome out{setup_reply(0), SerialSettings{line_baud_, 8, parity, 1}};
  const auto baud = line_baud_;
  options_.stored_parity = parity;
  power_on();
  line_baud_ = baud;
  baud_fixed_ = true;
  return out;
}

SimulatedDevice::Outcome SimulatedDevice::on_dcl(const Command&, Clock::time_point) {
  return {};  // no function, no reply [CMD DCL]
}

}  // namespace rheo::daq::spider8
