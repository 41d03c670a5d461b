// `rheo spider8 probe` and `rheo spider8 read`: the SPIDER8 amplifier from the command line.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "daq/spider8/capabilities.hpp"
#include "daq/spider8/driver.hpp"
#include "daq/transport/transport.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::app {
namespace {

namespace s8 = daq::spider8;

struct Spider8Options {
  std::string port;
  unsigned baud = 0;  // 0: the profile's operating baud, else 9600
  std::string profile;
  std::vector<int> channels{0, 1, 2};
  double rate_hz = 50;
  std::size_t count = 10;
  std::vector<double> ranges;
  std::vector<std::string> bridges;
  std::string filter = "bessel";
  double cutoff_hz = -1;  // -1: the highest allowed at the rate
  bool tare = false;
  bool csv = false;
};

Spider8Options& options() {
  static Spider8Options o;
  return o;
}

template <class T>
T pick(const std::vector<T>& values, std::size_t i, const T& fallback, const char* option) {
  if (values.empty()) return fallback;
  if (values.size() == 1) return values[0];
  if (i >= values.size())
    throw InputError({"", 0, option}, fmt::format("expected one value per channel, got {}", values.size()));
  return values[i];
}

// rate_given/filter_given: the option was on the command line (it then overrides the profile).
s8::DriverConfig read_config(const Spider8Options& o, bool rate_given, bool filter_given) {
  s8::DriverConfig config;
  if (!o.profile.empty()) {
    const auto rig = profile::resolve_profile(o.profile);
    config = s8::DriverConfig::from_profile(rig);
    if (rate_given) config.sample_rate_hz = o.rate_hz;
  } else {
    for (std::size_t i = 0; i < o.channels.size(); ++i) {
      s8::ChannelConfig ch;
      ch.channel = o.channels[i];
      ch.range_mV_per_V = pick(o.ranges, i, 3.0, "--range-mVV");
      ch.bridge = pick(o.bridges, i, std::string("full"), "--bridge");
      config.channels.push_back(ch);
    }
    config.sample_rate_hz = o.rate_hz;
    config.filter = o.filter;
    config.operating_baud = 9600;
  }
  if (o.baud != 0) config.operating_baud = o.baud;
  if (filter_given) config.filter = o.filter;
  if (o.cutoff_hz >= 0) {
    config.cutoff_hz = o.cutoff_hz;
  } else if (o.profile.empty() || rate_given) {
    const auto allowed = s8::allowed_cutoffs_hz(config.sample_rate_hz);
    if (!allowed.empty()) config.cutoff_hz = allowed.front();
  }
  return config;
}

std::unique_ptr<daq::Transport> open_port(const Spider8Options& o, const s8::DriverConfig& config) {
  if (o.port.empty()) throw InputError({"", 0, "--port"}, "expected a device path or tcp:HOST:PORT");
  return daq::open_transport(o.port, config.power_on);
}

void report_event(const s8::DriverEvent& e) {
  std::cerr << fmt::format("spider8: {} at sample {}: {}\n", s8::to_string(e.kind), e.at_sample, e.message);
}

void probe() {
  const auto& o = options();
  auto config = read_config(o, false, false);
  if (o.baud == 0 && o.profile.empty()) config.operating_baud = config.power_on.baud;
  auto link = open_port(o, config);
  s8::Driver amp(*link, config, report_event);
  const auto id = amp.start_session();
  fmt::print("device    {}\n", id.text);
  fmt::print("maker     {}\ntype      {}\nserial    {}\nfirmware  {}\n", id.maker, id.type, id.serial, id.firmware);
  fmt::print("link      {}\n", link->describe());
  fmt::print("channels\n");
  for (const auto& [channel, type] : amp.modules())
    fmt::print("  {:>2}  {}  {}\n", channel, type, s8::describe_module(type));
}

void read(CLI::App& cmd) {
  const auto& o = options();
  const auto config = read_config(o, cmd.count("--rate") > 0, cmd.count("--filter") > 0);
  auto link = open_port(o, config);
  s8::Driver amp(*link, config, report_event);
  amp.start_session();
  amp.configure();
  if (o.tare) amp.tare();
  amp.start();
  const bool physical = !o.profile.empty();
  std::size_t printed = 0;
  while (printed < o.count) {
    const auto block = amp.read();
    for (std::size_t r = 0; r < block.rows && printed < o.count; ++r, ++printed) {
      std::string line = std::to_string(block.first_sample + r);
      for (std::size_t c = 0; c < block.channels.size(); ++c) {
        const double v = physical ? block.physical[block.at(r, c)] : block.mV_per_V[block.at(r, c)];
        line += o.csv ? fmt::format(",{:.6g}", v) : fmt::format(" {:12.6f}", v);
      }
      std::cout << line << '\n';
    }
  }
  std::cout.flush();
  amp.stop();
}

}  // namespace

void add_spider8_commands(CLI::App& rheo) {
  auto* cmd = rheo.add_subcommand("spider8", "talk to an HBM SPIDER8 amplifier (RS-232, TCP serial server, pty)");
  cmd->require_subcommand(1);
  auto& o = options();

  auto* probe_cmd = cmd->add_subcommand("probe", "identify the device and list its modules and channels");
  probe_cmd->add_option("--port", o.port, "serial device, pty path or tcp:HOST:PORT")->required();
  probe_cmd->add_option("--baud", o.baud, "switch to this baud rate after EST? (BDR)");
  probe_cmd->callback(probe);

  auto* read_cmd = cmd->add_subcommand("read", "configure, stream N rows and print them: index, then each channel");
  read_cmd->add_option("--port", o.port, "serial device, pty path or tcp:HOST:PORT")->required();
  read_cmd->add_option("--channels", o.channels, "analog channels, e.g. 0,1,2")->delimiter(',');
  read_cmd->add_option("--rate", o.rate_hz, "samples per second per channel (an ICR rate: 1, 2, 5, 10, 25, 50, ...)");
  read_cmd->add_option("--count", o.count, "rows to print");
  read_cmd->add_option("--range-mVV", o.ranges, "measuring range per channel: 3, 12, 125 or 500 mV/V")->delimiter(',');
  read_cmd->add_option("--bridge", o.bridges, "bridge per channel: full, half or quarter")->delimiter(',');
  read_cmd->add_option("--baud", o.baud, "switch to this baud rate after EST? (BDR)");
  read_cmd->add_option("--filter", o.filter, "mean, butterworth or bessel");
  read_cmd->add_option("--cutoff", o.cutoff_hz, "filter cut-off in Hz (default: the highest allowed at the rate)");
  read_cmd->add_option("--profile", o.profile, "rig profile: channels, ranges, calibration -> physical units");
  read_cmd->add_flag("--tare", o.tare, "tare before streaming");
  read_cmd->add_flag("--csv", o.csv, "comma-separated");
  read_cmd->callback([read_cmd] { read(*read_cmd); });
}

}  // namespace rheo::app
