#include "daq/spider8/device_server.hpp"

#include <random>
#include <string>
#include <thread>

#include "daq/transport/paced_transport.hpp"

namespace rheo::daq::spider8 {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {
// The device's input buffer holds about 120 characters (§1 Flow control).
constexpr std::size_t input_buffer_chars = 120;
}  // namespace

void ServerFaults::disconnect_for(ms duration, bool power_cycle) {
  std::lock_guard lock(mutex_);
  deaf_until_ = Clock::now() + duration;
  power_cycle_ = power_cycle;
  disconnect_pending_ = true;
}

DeviceServer::DeviceServer(SimulatorOptions options, std::shared_ptr<SignalSource> signals, bool pace_to_baud)
    : device_(options, std::move(signals)),
      pace_(pace_to_baud),
      seed_(options.seed),
      bdr_reset_(options.assumptions.bdr_reset) {}

ServerStats DeviceServer::stats() const {
  std::lock_guard lock(mutex_);
  auto s = stats_;
  s.rows_produced = device_.rows_produced();
  s.overruns = device_.overruns();
  return s;
}

void DeviceServer::run(DeviceEndpoint& endpoint, const std::atomic<bool>& stop) {
  while (!stop) {
    auto link = endpoint.accept(100ms);
    if (!link) continue;
    {
      std::lock_guard lock(mutex_);
      ++stats_.connections;
    }
    serve(*link, stop);
  }
}

void DeviceServer::serve(Transport& link, const std::atomic<bool>& stop) {
  PacedTransport out(std::make_unique<detail::TransportRef>(link), pace_);
  {
    std::lock_guard lock(mutex_);
    out.configure(device_.line_settings());
  }
  std::string line;
  bool line_error = false;
  std::uint64_t errors_seen = link.line_errors();
  std::uint8_t buffer[512];
  try {
    while (!stop) {
      const auto n = link.read_some(buffer, 5ms);
      const auto now = Clock::now();
      {
        std::unique_lock faults_lock(faults_.mutex_);
        if (now < faults_.deaf_until_) {
          line.clear();
          continue;
        }
        if (faults_.disconnect_pending_) {
          faults_.disconnect_pending_ = false;
          line.clear();
          if (faults_.power_cycle_) {
            std::lock_guard lock(mutex_);
            device_.power_on();
            out.configure(device_.line_settings());
          }
          continue;  // what arrived during the outage is lost with it
        }
      }
      if (faults_.overrun_.exchange(false)) {
        std::lock_guard lock(mutex_);
        device_.force_overrun();
      }
      {
        std::lock_guard lock(mutex_);
        device_.advance(now);
      }
      if (n == 0) continue;
      if (const auto errors = link.line_errors(); errors != errors_seen) {
        errors_seen = errors;
        line_error = true;
      }
      for (std::size_t i = 0; i < n; ++i) {
        const auto b = buffer[i];
        if (b != '\n') {
          if (line.size() < 4 * input_buffer_chars) line += static_cast<char>(b);
          continue;
        }
        handle_line(out, line, line_error);
        line.clear();
        line_error = false;
      }
    }
  } catch (const LinkError&) {
    // The host went away; run() waits for the next one. The device keeps its state, as a real one
    // does when the cable is pulled.
  }
}

void DeviceServer::handle_line(Transport& out, std::string_view line, bool line_error) {
  // A host at the wrong baud rate is line noise to the device: no reply it could read.
  if (const auto peer = out.peer_settings()) {
    std::lock_guard lock(mutex_);
    if (!device_.accepts_baud(peer->baud)) return;
    device_.adopt_baud(peer->baud);
    // After power-on the device answers at 9600 or its stored rate, whichever the host uses.
    if (out.settings().baud != device_.line_settings().baud) out.configure(device_.line_settings());
    if (peer->parity != device_.line_settings().parity) line_error = true;
  }
  if (faults_.parity_errors_ > 0) {
    --faults_.parity_errors_;
    line_error = true;
  }
  std::string garbled;
  if (faults_.unknown_commands_ > 0) {
    --faults_.unknown_commands_;
    garbled = "X" + std::string(line);  // not three letters any more
    line = garbled;
  }
  SimulatedDevice::Outcome outcome;
  {
    std::lock_guard lock(mutex_);
    outcome = device_.handle(line, line_error, Clock::now());
    ++stats_.commands;
  }
  if (outcome.reply.empty()) return;
  if (const int delay = faults_.reply_delay_ms_; delay > 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(delay));
  if (const unsigned garbage = faults_.garbage_bytes_.exchange(0); garbage > 0) {
    std::mt19937 noise(static_cast<std::uint32_t>(seed_ + stats_.commands));
    std::vector<std::uint8_t> junk(garbage);
    for (auto& b : junk) b = static_cast<std::uint8_t>(0x80 | (noise() & 0x7f));
    out.write(junk);
  }
  out.write(outcome.reply);
  {
    std::lock_guard lock(mutex_);
    stats_.bytes_sent += outcome.reply.size();
  }
  if (outcome.switch_to) {
    // The device resets after BDR/BDP (§9.7: ~50 ms) and then talks at the new format.
    std::this_thread::sleep_for(bdr_reset_);
    out.configure(*outcome.switch_to);
  }
}

}  // namespace rheo::daq::spider8
