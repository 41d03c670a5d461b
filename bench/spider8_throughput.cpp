// Sustained acquisition from the baud-paced simulated SPIDER8 through the real driver over a pty,
// sequence-checked: every value must be the simulator's sequence pattern at its sample index.
// Reports the values per second achieved against the link's theoretical limit (2 bytes per value
// at baud / bits-per-character characters per second, spider8-protocol.md §5), and the line utilisation.
//
//   spider8_throughput --duration-s 1800 --baud 76800 --channels 1
//   spider8_throughput --duration-s 15 --rate 4800   # faster than the link: measures the link
//                                                    # itself until the device buffer overruns
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <map>
#include <thread>

#include "daq/spider8/capabilities.hpp"
#include "daq/spider8/device_server.hpp"
#include "daq/spider8/driver.hpp"
#include "daq/transport/device_endpoint.hpp"
#include "daq/transport/serial_transport.hpp"

namespace s8 = rheo::daq::spider8;
using namespace std::chrono_literals;

int main(int argc, char** argv) {
  CLI::App app{"SPIDER8 acquisition throughput against the baud-paced simulator"};
  double duration_s = 60;
  unsigned baud = 76800;
  std::size_t channels = 1;
  double poll_period_s = 0.5;
  double forced_rate_hz = 0;
  app.add_option("--duration-s", duration_s, "acquisition time");
  app.add_option("--baud", baud, "operating baud rate (BDR)");
  app.add_option("--channels", channels, "number of channels (0, 1, ...)")->check(CLI::Range(1, 8));
  app.add_option("--poll-period-s", poll_period_s, "seconds of samples per MSV?/OMB? cycle");
  app.add_option("--rate", forced_rate_hz, "ICR rate to use instead of the highest sustainable one");
  CLI11_PARSE(app, argc, argv);

  const rheo::daq::SerialSettings link{baud, 8, rheo::daq::Parity::even, 1};
  const auto rate =
      forced_rate_hz > 0 ? std::optional<double>(forced_rate_hz) : s8::highest_sustainable_rate_hz(link, channels);
  if (!rate) {
    fmt::print(stderr, "no ICR rate fits {} channels on {}\n", channels, to_string(link));
    return 1;
  }
  std::map<int, double> ranges;
  s8::DriverConfig config;
  for (std::size_t c = 0; c < channels; ++c) {
    ranges[static_cast<int>(c)] = 3.0;
    config.channels.push_back({static_cast<int>(c), "full", 3.0, {}});
  }
  config.sample_rate_hz = *rate;
  config.cutoff_hz = s8::allowed_cutoffs_hz(*rate).front();
  config.operating_baud = baud;
  config.poll_period_s = poll_period_s;
  config.allow_rate_above_link = forced_rate_hz > 0;

  s8::SimulatorOptions options;
  // Channels beyond the motherboard's four CF channels must be bridge modules for the check.
  options.modules = {5051, 5051, 5052, 5052, 5053, 5053, 5053, 5053, 5055, 5056};
  s8::DeviceServer simulator(options, std::make_shared<s8::SequenceSignal>(ranges), true);
  auto endpoint = rheo::daq::open_device_endpoint("pty");
  std::atomic<bool> stop{false};
  std::thread device([&] { simulator.run(*endpoint, stop); });

  rheo::daq::SerialTransport host(endpoint->address(), config.power_on);
  s8::Driver amp(host, config, [](const s8::DriverEvent& e) {
    fmt::print(stderr, "event {} at {}: {}\n", s8::to_string(e.kind), e.at_sample, e.message);
  });
  amp.start_session();
  amp.configure();
  amp.start();
  // The clock starts once the first block is in: before it the driver waits for a block's worth
  // of samples and the line is idle by design.
  auto bytes_before = amp.stats().bytes_received;
  auto started = std::chrono::steady_clock::now();
  bool first = true;
  std::uint64_t rows = 0, wrong = 0, blocks = 0, next = 0, discontinuities = 0;
  double next_report_s = 60;
  for (;;) {
    const auto b = amp.read();
    ++blocks;
    if (b.first_sample != next) ++discontinuities;
    for (std::size_t r = 0; r < b.rows; ++r)
      for (std::size_t c = 0; c < b.channels.size(); ++c)
        if (b.raw[b.at(r, c)] != s8::SequenceSignal::expected_digits(b.channels[c], b.first_sample + r)) ++wrong;
    next = b.first_sample + b.rows;
    if (first) {
      first = false;
      started = std::chrono::steady_clock::now();
      bytes_before = amp.stats().bytes_received;
      continue;
    }
    rows += b.rows;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (elapsed >= next_report_s) {
      fmt::print(stderr, "{:.0f} s: {} rows, {} wrong, {} discontinuities\n", elapsed, rows, wrong, discontinuities);
      next_report_s += 60;
    }
    if (elapsed >= duration_s) break;
    if (forced_rate_hz > 0 && !amp.events().empty()) break;  // the burst has overrun the device buffer
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  amp.stop();
  stop = true;
  device.join();

  const double values = static_cast<double>(rows * channels);
  const double values_per_s = values / elapsed;
  const double link_values_per_s = s8::link_values_per_second(link);
  const double line_bytes_per_s = static_cast<double>(amp.stats().bytes_received - bytes_before) / elapsed;
  const auto& ev = amp.events();
  const auto count = [&](s8::DriverEvent::Kind k) {
    return std::count_if(ev.begin(), ev.end(), [&](const auto& e) { return e.kind == k; });
  };
  fmt::print("link                 {} ({:.1f} characters/s)\n", to_string(link),
             rheo::daq::characters_per_second(link));
  fmt::print(
      "configuration        {} channel(s) at {} /s ({})\n", channels, *rate,
      forced_rate_hz > 0 ? "forced: faster than the link can carry" : "highest ICR rate within 95 % of the link");
  fmt::print("duration             {:.1f} s\n", elapsed);
  fmt::print("rows                 {} in {} blocks after the first ({:.0f} rows/block)\n", rows, blocks - 1,
             static_cast<double>(rows) / static_cast<double>(std::max<std::uint64_t>(1, blocks - 1)));
  fmt::print("sequence             {} wrong values, {} discontinuities, {} gaps, {} overruns\n", wrong, discontinuities,
             count(s8::DriverEvent::Kind::gap), count(s8::DriverEvent::Kind::overrun));
  fmt::print("simulator            {} rows produced, {} delivered in all, {} left in the device buffer at the stop\n",
             simulator.stats().rows_produced, next, simulator.stats().rows_produced - next);
  fmt::print("delivered            {:.1f} of {:.1f} values/s offered ({:.2f} %)\n", values_per_s,
             *rate * static_cast<double>(channels), 100.0 * values_per_s / (*rate * static_cast<double>(channels)));
  fmt::print("link throughput      {:.1f} of {:.1f} values/s theoretical ({:.1f} %)\n", values_per_s, link_values_per_s,
             100.0 * values_per_s / link_values_per_s);
  fmt::print("line utilisation     {:.1f} of {:.1f} bytes/s device->host ({:.1f} %, protocol overhead included)\n",
             line_bytes_per_s, rheo::daq::characters_per_second(link),
             100.0 * line_bytes_per_s / rheo::daq::characters_per_second(link));
  return wrong == 0 && discontinuities == 0 ? 0 : 2;
}
