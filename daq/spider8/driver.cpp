#include "daq/spider8/driver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "daq/spider8/capabilities.hpp"

namespace rheo::daq::spider8 {

using namespace std::chrono_literals;

namespace {

std::string shown(const std::string& command) {
  auto s = command;
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

bool transient(int c) { return c == code::parity || c == code::unknown_command; }

}  // namespace

Refused::Refused(std::string command, int c)
    : std::runtime_error(fmt::format("SPIDER8 refused '{}': {} (EST? {})", shown(command), describe_code(c), c)),
      command_(shown(command)),
      code_(c) {}

Refused::Refused(std::string command, int c, const std::string& context)
    : std::runtime_error(
          fmt::format("SPIDER8 refused '{}': {} (EST? {}); {}", shown(command), describe_code(c), c, context)),
      command_(shown(command)),
      code_(c) {}

std::string_view to_string(DriverEvent::Kind kind) {
  switch (kind) {
    case DriverEvent::Kind::warning:
      return "warning";
    case DriverEvent::Kind::resync:
      return "resync";
    case DriverEvent::Kind::reread:
      return "reread";
    case DriverEvent::Kind::link_lost:
      return "link_lost";
    case DriverEvent::Kind::link_restored:
      return "link_restored";
    case DriverEvent::Kind::gap:
      return "gap";
    case DriverEvent::Kind::overrun:
      return "overrun";
  }
  return "?";
}

DriverConfig DriverConfig::from_profile(const profile::RigProfile& rig) {
  DriverConfig config;
  for (const auto* ch : {&rig.normal_force, &rig.tangential_force, &rig.bed_height}) {
    ChannelConfig c;
    c.channel = ch->amplifier_channel;
    c.bridge = std::string(profile::to_string(ch->bridge));
    c.range_mV_per_V = ch->range_mV_per_V;
    c.calibration = Calibration{ch->role, ch->unit, ch->nominal_value, ch->sensitivity_mV_per_V, ch->zero_mV_per_V};
    config.channels.push_back(c);
  }
  config.sample_rate_hz = rig.amplifier.sample_rate_hz;
  config.filter = rig.amplifier.filter;
  config.cutoff_hz = rig.amplifier.filter_cutoff_hz;
  config.power_on = serial_settings(rig.amplifier.link);
  config.operating_baud = rig.amplifier.operating_baud;
  apply_overrides(config.assumptions, rig.amplifier.assumptions, rig.source_path);
  return config;
}

Driver::Driver(Transport& transport, DriverConfig config, EventSink on_event)
    : link_(transport), config_(std::move(config)), on_event_(std::move(on_event)) {
  ordered_ = config_.channels;
  std::sort(ordered_.begin(), ordered_.end(), [](const auto& a, const auto& b) { return a.channel < b.channel; });
}

void Driver::emit(DriverEvent::Kind kind, std::string message, std::uint64_t lost) {
  DriverEvent e{kind, next_sample_, lost, 0, std::move(message)};
  events_.push_back(e);
  if (on_event_) on_event_(e);
}

std::chrono::milliseconds Driver::reply_time(std::size_t reply_bytes) const {
  const double line_s = static_cast<double>(reply_bytes) / characters_per_second(link_.settings());
  return config_.reply_timeout + std::chrono::milliseconds(static_cast<long>(1500.0 * line_s));
}

void Driver::send(const std::string& command) {
  link_.write(command);
  ++stats_.commands;
}

void Driver::call_while_waiting() {
  if (!config_.while_waiting) return;
  const auto now = Clock::now();
  if (now - last_while_waiting_ < config_.while_waiting_interval) return;
  last_while_waiting_ = now;
  config_.while_waiting();
}

std::size_t Driver::read_waiting(std::uint8_t* buffer, std::size_t size, std::chrono::milliseconds wait) {
  if (config_.while_waiting) {
    call_while_waiting();
    wait = std::min(wait, config_.while_waiting_interval);
  }
  return link_.read_some(std::span<std::uint8_t>(buffer, size), wait);
}

void Driver::sleep_waiting(std::chrono::duration<double> duration) {
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(duration);
  for (auto now = Clock::now(); now < end; now = Clock::now()) {
    call_while_waiting();
    const auto slice =
        config_.while_waiting ? std::min<Clock::duration>(end - now, config_.while_waiting_interval) : end - now;
    std::this_thread::sleep_for(slice);
  }
}

void Driver::drain(std::chrono::milliseconds quiet) {
  std::uint8_t scratch[512];
  while (link_.read_some(scratch, quiet) > 0) {
  }
  pending_.clear();
  link_.discard_input();
}

std::optional<std::string> Driver::receive_line(Clock::time_point deadline) {
  std::uint8_t buffer[512];
  for (;;) {
    auto frame = take_line(pending_);
    if (frame.framing != Framing::incomplete) {
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(frame.consumed));
      if (frame.framing == Framing::malformed) {
        ++stats_.resyncs;
        emit(DriverEvent::Kind::resync, "dropped garbage: " + frame.problem);
        return std::nullopt;
      }
      return frame.text;
    }
    const auto now = Clock::now();
    if (now >= deadline) return std::nullopt;
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now) + 1ms;
    const auto n = read_waiting(buffer, sizeof buffer, wait);
    stats_.bytes_received += n;
    pending_.insert(pending_.end(), buffer, buffer + n);
  }
}

std::string Driver::transact(const std::string& command) { return transact(command, config_.retries); }

std::string Driver::transact(const std::string& command, unsigned retries) {
  for (unsigned attempt = 0; attempt <= retries; ++attempt) {
    if (attempt > 0) {
      ++stats_.retries;
      drain(20ms);
    } else if (!pending_.empty()) {
      // Left over from an earlier reply (a duplicated byte, a reply that came late): it answers
      // nothing we are about to ask.
      drain(0ms);
    }
    const auto errors_before = link_.line_errors();
    send(command);
    // Identity and module lists are the long replies; the rest fit in 16 bytes ("4,30000,0").
    const bool long_reply = command.starts_with("IDN") || command.starts_with("AID");
    const auto line = receive_line(Clock::now() + reply_time(long_reply ? 96 : 16));
    if (!line) continue;
    if (link_.line_errors() != errors_before) {
      ++stats_.resyncs;
      emit(DriverEvent::Kind::resync, fmt::format("reply to '{}' had a parity error", shown(command)));
      continue;
    }
    return *line;
  }
  throw NoReply(
      fmt::format("no valid reply to '{}' from {} after {} tries", shown(command), link_.describe(), retries + 1));
}

int Driver::read_error_code(const std::string& after_command) {
  for (unsigned attempt = 0; attempt <= config_.retries; ++attempt) {
    const auto text = transact(command::est());
    try {
      const auto r = parse_setup_reply(text);
      if (r.kind == SetupReply::Kind::refused) continue;
      return r.code;
    } catch (const ProtocolError& e) {
      ++stats_.resyncs;
      emit(DriverEvent::Kind::resync, fmt::format("EST? after '{}': {}", shown(after_command), e.what()));
    }
  }
  throw NoReply(fmt::format("no readable EST? after '{}' from {}", shown(after_command), link_.describe()));
}

void Driver::setup(const std::string& command) {
  int last_code = 0;
  for (unsigned attempt = 0; attempt <= config_.retries; ++attempt) {
    SetupReply r;
    try {
      r = parse_setup_reply(transact(command));
    } catch (const ProtocolError& e) {
      ++stats_.resyncs;
      emit(DriverEvent::Kind::resync, fmt::format("reply to '{}': {}", shown(command), e.what()));
      continue;
    }
    if (r.kind == SetupReply::Kind::ok) return;
    if (r.kind == SetupReply::Kind::code) {
      if (is_warning(r.code)) {
        emit(DriverEvent::Kind::warning, fmt::format("'{}': {} ({})", shown(command), describe_code(r.code), r.code));
        return;
      }
      throw Refused(command, r.code);
    }
    last_code = read_error_code(command);
    // A parity error or a garbled command is line noise: send it again. So is a refusal whose
    // reason is already gone (0: the "?" belonged to something else).
    if (!transient(last_code) && last_code != code::none) throw Refused(command, last_code);
    ++stats_.retries;
  }
  throw Refused(command, last_code, fmt::format("still refused after {} tries", config_.retries + 1));
}

std::vector<SerialSettings> Driver::formats_to_try() const {
  // The format we last talked at (a reconnect), then the power-on baud that always works (§1),
  // each at the configured parity and then the other, then the operating baud, and last every
  // other rate the device can have been switched to by an earlier session.
  const auto base = config_.power_on;
  const auto other = base.parity == Parity::none ? Parity::even : Parity::none;
  std::vector<SerialSettings> tries;
  auto with = [&](unsigned baud, Parity parity) {
    auto s = base;
    s.baud = baud;
    s.parity = parity;
    if (std::find(tries.begin(), tries.end(), s) == tries.end()) tries.push_back(s);
  };
  with(link_.settings().baud, link_.settings().parity);
  with(base.baud, base.parity);
  with(base.baud, other);
  with(config_.operating_baud, base.parity);
  with(config_.operating_baud, other);
  for (auto it = config_.assumptions.bdr_codes.rbegin(); it != config_.assumptions.bdr_codes.rend(); ++it) {
    if (it->first < 9600) continue;  // nobody switches a SPIDER8 below its power-on rate
    with(it->first, base.parity);
    with(it->first, other);
  }
  return tries;
}

std::optional<int> Driver::first_answer_to_est(const std::vector<SerialSettings>& formats) {
  for (const auto& settings : formats) {
    if (!(link_.settings() == settings)) {
      link_.configure(settings);
      drain(10ms);
    }
    try {
      const auto r = parse_setup_reply(transact(command::est(), 1));
      if (r.kind == SetupReply::Kind::refused) continue;
      // 10001: the device sees our parity bits wrong; [ITOM] switches the host to the other parity.
      if (r.code == code::parity) continue;
      return r.code;
    } catch (const NoReply&) {
      continue;
    } catch (const ProtocolError&) {
      continue;
    }
  }
  return std::nullopt;
}

void Driver::switch_to_operating_baud() {
  const auto it = config_.assumptions.bdr_codes.find(config_.operating_baud);
  if (it == config_.assumptions.bdr_codes.end())
    throw std::invalid_argument(
        fmt::format("operating baud {} is not one the SPIDER8 can switch to", config_.operating_baud));
  setup(command::bdr(it->second));
  sleep_waiting(config_.assumptions.after_baud_switch);
  auto s = link_.settings();
  s.baud = config_.operating_baud;
  link_.configure(s);
  drain(10ms);
  // After BDR the device resets; [ITOM] saw "?", 10001, then a clean reply.
  for (unsigned i = 0; i < config_.assumptions.est_attempts_after_baud_switch; ++i) {
    try {
      const auto r = parse_setup_reply(transact(command::est()));
      if (r.kind != SetupReply::Kind::refused && r.code != code::parity) return;
    } catch (const ProtocolError&) {
    } catch (const NoReply&) {
    }
  }
  throw NoReply(
      fmt::format("the SPIDER8 did not answer at {} baud after BDR on {}", config_.operating_baud, link_.describe()));
}

bool Driver::establish() {
  const auto formats = formats_to_try();
  const auto answer = first_answer_to_est(formats);
  if (!answer)
    throw NoReply(fmt::format("no SPIDER8 answers EST? on {} (tried {} formats)", link_.describe(), formats.size()));
  if (link_.settings().baud == config_.operating_baud) return *answer == code::reset_state;
  switch_to_operating_baud();
  return true;  // BDR resets the device
}

Identity Driver::start_session() {
  link_.configure(config_.power_on);
  establish();
  configured_ = false;
  return identify();
}

Identity Driver::identify() {
  for (unsigned attempt = 0; attempt <= config_.retries; ++attempt) {
    try {
      return parse_identity(transact(command::idn()));
    } catch (const ProtocolError& e) {
      ++stats_.resyncs;
      emit(DriverEvent::Kind::resync, std::string("IDN?: ") + e.what());
    }
  }
  throw NoReply("no readable IDN? reply from " + link_.describe());
}

std::vector<std::pair<int, int>> Driver::modules() {
  for (unsigned attempt = 0; attempt <= config_.retries; ++attempt) {
    try {
      return parse_aid(transact(command::aid()));
    } catch (const ProtocolError& e) {
      ++stats_.resyncs;
      emit(DriverEvent::Kind::resync, std::string("AID?: ") + e.what());
    }
  }
  throw NoReply("no readable AID? reply from " + link_.describe());
}

void Driver::apply_configuration() {
  AcquisitionRequest request;
  for (const auto& ch : ordered_) request.channels.push_back({ch.channel, ch.bridge, ch.range_mV_per_V});
  request.sample_rate_hz = config_.sample_rate_hz;
  request.filter = config_.filter;
  request.cutoff_hz = config_.cutoff_hz;
  check_request(request, modules(),
                config_.allow_rate_above_link ? std::nullopt : std::optional<SerialSettings>(link_.settings()));

  // Setup commands are refused while measuring (10011); STP is harmless when idle.
  setup(command::stp());
  setup(command::act(all_channels, act_mode::passive));
  for (const auto& ch : ordered_)
    setup(command::asa(ch.channel, *bridge_mode(ch.bridge), *bridge_range_code(ch.range_mV_per_V)));
  for (const auto& ch : ordered_) setup(command::act(ch.channel, config_.assumptions.act_measure_mode));
  setup(command::icr(*icr_code(config_.sample_rate_hz)));
  // ASF after ICR [CMD ASF].
  if (config_.cutoff_hz == 0)
    setup(command::asf(Filter::mean, no_filter_cutoff));
  else
    setup(command::asf(*filter_from_name(config_.filter), *cutoff_code(config_.cutoff_hz)));
  configured_ = true;
}

void Driver::configure() { apply_configuration(); }

void Driver::tare() {
  setup(command::tar());
  tare_digits_.clear();
  for (const auto& ch : ordered_) {
    const auto text = transact(command::tav_query(ch.channel));
    const auto values = parse_numbers(text);
    if (values.size() != 1) throw ProtocolError(fmt::format("TAV?{}: expected one number, got '{}'", ch.channel, text));
    tare_digits_.emplace_back(ch.channel, values[0]);
  }
}

void Driver::restore_tare() {
  for (const auto& [channel, digits] : tare_digits_) setup(command::tav(channel, digits));
}

void Driver::start_acquisition() {
  try {
    setup(command::msv(0, 1, trigger_now, 1));
  } catch (const Refused& e) {
    // Only a repeated MSV (its first reply lost) finds the device measuring: the first one worked.
    if (e.code() != code::measuring) throw;
  }
  segment_started_ = Clock::now();
  segment_first_sample_ = next_sample_;
  streaming_ = true;
}

void Driver::start() {
  if (!configured_) throw std::logic_error("SPIDER8 driver: configure() before start()");
  next_sample_ = 0;
  start_acquisition();
}

void Driver::stop() {
  streaming_ = false;
  setup(command::stp());
}

void Driver::restart_after_loss(DriverEvent::Kind kind, const std::string& why) {
  // The samples between the last one delivered and the restart are gone; estimate how many from
  // the time elapsed on the device's clock (rate × wall time, the best the host can know).
  try {
    setup(command::stp());
  } catch (const Refused& e) {
    if (e.code() == code::reset_state) throw;
  }
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - segment_started_).count();
  const auto expected =
      segment_first_sample_ +
      static_cast<std::uint64_t>(std::llround(elapsed_s * config_.device_clock_scale * config_.sample_rate_hz));
  const std::uint64_t lost = expected > next_sample_ ? expected - next_sample_ : 0;
  const auto at = next_sample_;
  next_sample_ += lost;
  omb_in_flight_ = false;
  start_acquisition();
  DriverEvent e{kind, at, lost, next_sample_,
                fmt::format("{}: about {} samples lost from sample {} on; acquisition restarted at sample {}", why,
                            lost, at, next_sample_)};
  events_.push_back(e);
  if (on_event_) on_event_(e);
}

void Driver::recover_link(const std::string& why, bool device_reset) {
  emit(DriverEvent::Kind::link_lost, why);
  const bool block_in_flight = omb_in_flight_;
  std::string last_problem = why;
  for (unsigned attempt = 0; attempt < config_.reconnect_attempts; ++attempt) {
    if (attempt > 0) sleep_waiting(config_.reconnect_wait);
    try {
      link_.reopen();
      pending_.clear();
      const bool was_reset = establish() || device_reset;
      ++stats_.reconnects;
      // The device kept measuring and no block was lost on the way: carry on where we were.
      if (!was_reset && streaming_ && !block_in_flight) {
        const auto status = parse_msv_status(transact(command::msv_query()));
        if (status.status == 4) {
          emit(DriverEvent::Kind::link_restored, "link back; the device kept measuring, nothing lost");
          return;
        }
      }
      if (configured_) {
        apply_configuration();
        restore_tare();
      }
      if (streaming_)
        restart_after_loss(DriverEvent::Kind::gap,
                           was_reset ? "the device reset while the link was down" : "link lost: " + why);
      emit(DriverEvent::Kind::link_restored,
           was_reset ? "link back; device reset and reconfigured" : "link back; reconfigured");
      return;
    } catch (const LinkError& e) {
      last_problem = e.what();
    } catch (const ProtocolError& e) {
      last_problem = e.what();
    } catch (const Refused& e) {
      last_problem = e.what();
    }
  }
  throw NoReply(fmt::format("lost the SPIDER8 on {} ({}) and could not get it back after {} attempts: {}",
                            link_.describe(), why, config_.reconnect_attempts, last_problem));
}

SampleBlock Driver::make_block(const std::vector<std::int16_t>& values, std::size_t rows) {
  SampleBlock b;
  b.first_sample = next_sample_;
  b.rate_hz = config_.sample_rate_hz;
  b.rows = rows;
  for (const auto& ch : ordered_) {
    b.channels.push_back(ch.channel);
    b.units.push_back(ch.calibration ? ch.calibration->unit : "mV/V");
  }
  b.raw = values;
  b.mV_per_V.resize(values.size());
  b.physical.resize(values.size());
  const auto n = ordered_.size();
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto& ch = ordered_[i % n];
    b.mV_per_V[i] = digits_to_mV_per_V(values[i], ch.range_mV_per_V);
    b.physical[i] = ch.calibration ? ch.calibration->physical(b.mV_per_V[i]) : std::numeric_limits<double>::quiet_NaN();
  }
  next_sample_ += rows;
  stats_.rows += rows;
  return b;
}

bool Driver::receive_block_bytes(std::size_t expected, Clock::time_point deadline) {
  std::uint8_t buffer[4096];
  bool noise = false;
  for (;;) {
    // Line noise ahead of the reply (bytes no reply starts with) is dropped.
    while (!pending_.empty() && pending_[0] != '#' && pending_[0] != '?' &&
           (pending_[0] >= 0x80 || pending_[0] < 0x20)) {
      pending_.erase(pending_.begin());
      noise = true;
    }
    if (!pending_.empty() && pending_[0] == '?') break;
    if (pending_.size() >= expected) break;
    const auto now = Clock::now();
    if (now >= deadline) break;
    const auto got = read_waiting(buffer, sizeof buffer,
                                  std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now) + 1ms);
    stats_.bytes_received += got;
    pending_.insert(pending_.end(), buffer, buffer + got);
  }
  return noise;
}

Driver::BlockOutcome Driver::block_refused(long rows) {
  // Nothing was read out. Find out why.
  const auto line = receive_line(Clock::now() + reply_time(8));
  omb_in_flight_ = false;
  const int c = read_error_code(command::omb_query(rows));
  if (transient(c) || !line) return BlockOutcome::refused;
  throw Refused(command::omb_query(rows), c);
}

Driver::BlockOutcome Driver::reread_damaged_block(long rows, const std::string& problem, bool parity_clean) {
  // Corrupted, cut short or lengthened on the way. If the device started a block it has read the
  // rows out: move its read pointer back and read them again.
  const auto n = ordered_.size();
  const std::size_t expected = 2 * static_cast<std::size_t>(rows) * n + 4;
  const std::vector<std::uint8_t> received = pending_;
  drain(30ms);
  // A reply of exactly the block's length is the block with its header hit on the way ('#' turned
  // into '+'): the device did read the rows out, so it is re-read like any damaged block.
  const bool header_intact = received.size() >= 2 && received[0] == '#' && received[1] == '0';
  if (!header_intact && received.size() != expected) {
    last_unknown_block_ = fmt::format("{} of {} bytes by the deadline{}", received.size(), expected,
                                      received.empty() ? "" : fmt::format(", starting 0x{:02x}", received[0]));
    return BlockOutcome::unknown;
  }
  long sent_rows = rows;
  // A complete, shorter block means the device executed a shorter OMB? (a digit of ours lost).
  if (parity_clean && received.size() < expected && received.size() >= 4 && (received.size() - 4) % (2 * n) == 0 &&
      received[received.size() - 2] == '\r' && received.back() == '\n')
    sent_rows = static_cast<long>((received.size() - 4) / (2 * n));
  if (sent_rows == 0) {
    omb_in_flight_ = false;
    return BlockOutcome::reread;
  }
  try {
    setup(command::omb_move(-sent_rows));
  } catch (const Refused& e) {
    if (e.code() == code::reset_state) throw;
    last_unknown_block_ = fmt::format("OMB{} refused: {}", -sent_rows, e.what());
    return BlockOutcome::unknown;
  }
  omb_in_flight_ = false;
  ++stats_.rereads;
  const std::string why = !problem.empty() ? problem
                          : !parity_clean  ? std::string("parity or overrun error on the line")
                                           : fmt::format("{} of {} bytes arrived", received.size(), expected);
  emit(DriverEvent::Kind::reread,
       fmt::format("measurement block of {} rows arrived damaged ({}); read again", sent_rows, why));
  return BlockOutcome::reread;
}

Driver::BlockOutcome Driver::read_rows(long rows, SampleBlock& block) {
  const std::size_t values = static_cast<std::size_t>(rows) * ordered_.size();
  const std::size_t expected = 2 * values + 4;
  const auto errors_before = link_.line_errors();
  omb_in_flight_ = true;
  send(command::omb_query(rows));
  if (receive_block_bytes(expected, Clock::now() + reply_time(expected))) {
    ++stats_.resyncs;
    emit(DriverEvent::Kind::resync, "dropped line noise ahead of a measurement block");
  }
  if (!pending_.empty() && pending_[0] == '?') return block_refused(rows);
  const auto frame = take_block(pending_, values);
  const bool parity_clean = link_.line_errors() == errors_before;
  if (frame.framing == Framing::complete && parity_clean) {
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(frame.consumed));
    omb_in_flight_ = false;
    block = make_block(frame.values, static_cast<std::size_t>(rows));
    return BlockOutcome::ok;
  }
  return reread_damaged_block(rows, frame.problem, parity_clean);
}

SampleBlock Driver::read() {
  if (!streaming_) throw std::logic_error("SPIDER8 driver: start() before read()");
  const auto n = static_cast<long>(ordered_.size());
  const long max_rows = std::max(1L, static_cast<long>(config_.assumptions.max_values_per_omb) / n);
  const long target = std::clamp(std::lround(config_.sample_rate_hz * config_.poll_period_s), 1L, max_rows);
  for (;;) {
    try {
      if (omb_in_flight_) restart_after_loss(DriverEvent::Kind::gap, "a measurement block was lost in transit");
      const auto asked = std::chrono::steady_clock::now();
      const auto text = transact(command::msv_query());
      if (text == "?") {
        const int c = read_error_code(command::msv_query());
        if (c == code::reset_state) {
          recover_link("the device is in the reset state (power cycle?)", true);
          continue;
        }
        // MSV? itself is never refused for a reason of its own: a code here belongs to a command
        // whose reply was lost. Ask again, a bounded number of times.
        if (transient(c) || ++refused_polls_ <= config_.retries) {
          ++stats_.retries;
          continue;
        }
        throw Refused(command::msv_query(), c);
      }
      refused_polls_ = 0;
      MeasurementStatus st;
      try {
        st = parse_msv_status(text);
      } catch (const ProtocolError& e) {
        ++stats_.resyncs;
        emit(DriverEvent::Kind::resync, e.what());
        continue;
      }
      if (st.rows > 0 && (st.rows >= target || st.status != 4)) {
        SampleBlock block;
        switch (read_rows(std::min(st.rows, max_rows), block)) {
          case BlockOutcome::ok:
            block.rows_waiting = static_cast<std::uint64_t>(std::max(0L, st.rows - static_cast<long>(block.rows)));
            block.counted_at = asked;
            return block;
          case BlockOutcome::refused:
            ++stats_.retries;
            continue;
          case BlockOutcome::reread:
            continue;
          case BlockOutcome::unknown:
            restart_after_loss(DriverEvent::Kind::gap, "a measurement block could not be read and its rows are gone (" +
                                                           last_unknown_block_ + ")");
            continue;
        }
      }
      if (st.status == config_.assumptions.overrun_msv_status || st.status == 0 || st.status == 6) {
        const int c = read_error_code(command::msv_query());
        if (c == code::reset_state) {
          recover_link("the device is in the reset state (power cycle?)", true);
          continue;
        }
        const bool overrun = c == config_.assumptions.overrun_error_code;
        restart_after_loss(overrun ? DriverEvent::Kind::overrun : DriverEvent::Kind::gap,
                           overrun ? fmt::format("device buffer overrun (EST? {}: {})", c, describe_code(c))
                                   : fmt::format("the device stopped measuring (MSV? status {}, EST? {}: {})",
                                                 st.status, c, describe_code(c)));
        continue;
      }
      const double wait_s = static_cast<double>(target - st.rows) / config_.sample_rate_hz;
      sleep_waiting(std::chrono::duration<double>(std::clamp(wait_s, 0.001, config_.poll_period_s)));
    } catch (const NoReply& e) {
      recover_link(e.what());
    } catch (const LinkError& e) {
      recover_link(e.what());
    } catch (const Refused& e) {
      if (e.code() != code::reset_state) throw;
      recover_link(e.what(), true);
    }
  }
}

}  // namespace rheo::daq::spider8
