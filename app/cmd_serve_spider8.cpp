// `rheo serve spider8`: a simulated SPIDER8 served on a pty or a TCP port until stopped.
#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "daq/spider8/device_server.hpp"
#include "daq/transport/device_endpoint.hpp"
#include "forcelog/read.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::app {
namespace {

namespace s8 = daq::spider8;

std::atomic<bool> stop_requested{false};

extern "C" void request_stop(int) { stop_requested = true; }

struct ServeSpider8Options {
  std::string link = "pty";
  std::uint64_t seed = 1;
  double noise_digits = 2;
  std::vector<std::string> constants{"0=0.1", "1=0.05", "2=40"};
  std::string replay;
  std::string profile;
  bool no_pace = false;
  unsigned stored_baud = 9600;
  std::string parity = "even";
};

ServeSpider8Options& serve_options() {
  static ServeSpider8Options o;
  return o;
}

std::shared_ptr<s8::SignalSource> constant_source(const std::vector<std::string>& items) {
  std::map<int, double> values;
  for (const auto& item : items) {
    const auto eq = item.find('=');
    try {
      if (eq == std::string::npos) throw std::invalid_argument("no '='");
      values[std::stoi(item.substr(0, eq))] = std::stod(item.substr(eq + 1));
    } catch (const std::exception&) {
      throw InputError({"", 0, "--constant"}, fmt::format("expected CHANNEL=mV/V, got '{}'", item));
    }
  }
  return std::make_shared<s8::ConstantSignal>(values);
}

// A recorded force log played back as bridge signals: mV/V = zero + physical * sensitivity /
// nominal, the profile's calibration run backwards.
std::shared_ptr<s8::SignalSource> replay_source(const std::string& file, const std::string& profile_name) {
  const auto log = forcelog::read_forcelog(file);
  const auto rig = profile::resolve_profile(profile_name.empty() ? log.rig : profile_name);
  std::map<int, s8::ReplaySignal::Trace> traces;
  const auto add = [&](const profile::Channel& ch, const std::vector<double>& physical) {
    auto& tr = traces[ch.amplifier_channel];
    tr.t_s = log.t_s;
    for (double v : physical) tr.mV_per_V.push_back(ch.zero_mV_per_V + v * ch.sensitivity_mV_per_V / ch.nominal_value);
  };
  add(rig.normal_force, log.Fn_N);
  add(rig.tangential_force, log.Ft_N);
  add(rig.bed_height, log.delta_mm);
  return std::make_shared<s8::ReplaySignal>(std::move(traces));
}

void run() {
  const auto& o = serve_options();
  s8::SimulatorOptions sim;
  sim.seed = o.seed;
  sim.noise_digits = o.noise_digits;
  sim.stored_baud = o.stored_baud;
  if (o.parity != "even" && o.parity != "none")
    throw InputError({"", 0, "--parity"}, fmt::format("expected even or none, got '{}'", o.parity));
  sim.stored_parity = o.parity == "even" ? daq::Parity::even : daq::Parity::none;
  auto signals = o.replay.empty() ? constant_source(o.constants) : replay_source(o.replay, o.profile);
  s8::DeviceServer simulator(sim, std::move(signals), !o.no_pace);
  auto endpoint = daq::open_device_endpoint(o.link);
  std::cout << endpoint->address() << std::endl;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  simulator.run(*endpoint, stop_requested);
  const auto stats = simulator.stats();
  std::cerr << fmt::format("serve spider8: {} commands, {} bytes sent, {} rows produced, {} overruns\n", stats.commands,
                           stats.bytes_sent, stats.rows_produced, stats.overruns);
}

}  // namespace

void add_serve_spider8_command(CLI::App& serve) {
  auto* cmd = serve.add_subcommand("spider8", "serve a simulated SPIDER8; prints the device path or port first");
  auto& o = serve_options();
  cmd->add_option("--link", o.link, "pty, tcp:PORT or tcp:HOST:PORT (PORT 0 = any free port)");
  cmd->add_option("--seed", o.seed, "seed of the noise");
  cmd->add_option("--noise", o.noise_digits, "standard deviation of the noise, in digits (0 = none)");
  cmd->add_option("--constant", o.constants, "constant signal per channel, CHANNEL=mV/V")->delimiter(',');
  cmd->add_option("--replay", o.replay, "play a rheo-forcelog/1 file back through the profile's calibration");
  cmd->add_option("--profile", o.profile, "rig profile for --replay (default: the log's rig)");
  cmd->add_option("--stored-baud", o.stored_baud, "baud rate saved in the simulated EEPROM");
  cmd->add_option("--parity", o.parity, "parity saved in the simulated EEPROM: even or none");
  cmd->add_flag("--no-pace", o.no_pace, "answer at memory speed instead of the configured baud rate");
  cmd->callback(run);
}

}  // namespace rheo::app
