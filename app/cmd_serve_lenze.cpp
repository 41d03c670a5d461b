// `rheo serve lenze`: a simulated Lenze 8200 vector on a pty or a TCP port. The first line of
// standard output is the address to pass to --port; then one status line per change of state.
#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>

#include "app/commands.hpp"
#include "daq/lenze/device_server.hpp"
#include "daq/lenze/simulated_device.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::app {
namespace {

std::atomic<bool> sim_stop{false};
extern "C" void on_sim_signal(int) { sim_stop.store(true); }

struct SimLenzeArgs {
  std::string link = "pty";
  std::optional<int> address;
  std::string profile = "opalinski-2016";
  double load_Nm = 0;
  std::optional<double> watchdog_ms;
  std::optional<bool> slip_compensation;
  double slip_factor = 1.0;
  unsigned parity_errors = 0;
  std::optional<double> overcurrent_A;
  double reply_delay_ms = 5;
};

void run_sim_lenze(const SimLenzeArgs& a) {
  profile::RigProfile rig = profile::resolve_profile(a.profile);
  daq::lenze::SimulatorOptions o = daq::lenze::SimulatorOptions::from_profile(rig.drive);
  if (a.address) o.address = *a.address;
  if (a.watchdog_ms) o.watchdog_ms = *a.watchdog_ms;
  if (a.slip_compensation) o.settings.slip_compensation_pct = *a.slip_compensation ? 100.0 : 0.0;
  if (a.overcurrent_A) o.overcurrent_trip_A = *a.overcurrent_A;
  o.motor.slip_factor = a.slip_factor;
  daq::lenze::SimulatedDrive drive(o, daq::lenze::CodeTable::for_drive(rig.drive, rig.source_path));
  drive.set_load(std::make_shared<daq::lenze::ConstantLoad>(a.load_Nm));
  drive.inject_parity_errors(a.parity_errors);

  auto endpoint = daq::open_device_endpoint(a.link);
  std::printf("%s\n", endpoint->address().c_str());
  std::fflush(stdout);
  std::signal(SIGINT, on_sim_signal);
  std::signal(SIGTERM, on_sim_signal);
  std::signal(SIGPIPE, SIG_IGN);
  daq::lenze::ServerOptions serve;
  serve.reply_delay = std::chrono::milliseconds(static_cast<long>(a.reply_delay_ms));
  serve.on_status = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  daq::lenze::DeviceServer(drive, serve).run(*endpoint, sim_stop);
}

}  // namespace

void add_serve_lenze_command(CLI::App& serve) {
  auto args = std::make_shared<SimLenzeArgs>();
  CLI::App* cmd = serve.add_subcommand("lenze", "serve a simulated Lenze 8200 vector (LECOM-A/B) with a motor model");
  cmd->add_option("--link", args->link, "pty, or tcp:PORT (0 = any free port)")->capture_default_str();
  cmd->add_option("--address", args->address, "drive address C0009 (default: the profile's)")->check(CLI::Range(1, 99));
  cmd->add_option("--profile", args->profile, "rig profile file or id")->capture_default_str();
  cmd->add_option("--load-Nm", args->load_Nm, "constant load torque at the cell shaft, N m")->capture_default_str();
  cmd->add_option("--watchdog-ms", args->watchdog_ms, "silence before CE0 once C0126 turns monitoring on");
  cmd->add_option("--slip-compensation", args->slip_compensation,
                  "C0021 = 100 % (true) or 0 (false); default: the profile's");
  cmd->add_option("--slip-factor", args->slip_factor, "true rated slip / nameplate rated slip (warm rotor)")
      ->capture_default_str();
  cmd->add_option("--parity-errors", args->parity_errors, "answer the first N telegrams as if a parity error was seen");
  cmd->add_option("--overcurrent-A", args->overcurrent_A, "TRIP OC3/OC5 above this current (default 2 x rated)");
  cmd->add_option("--reply-delay-ms", args->reply_delay_ms, "reply turnaround")->capture_default_str();
  cmd->callback([args] { run_sim_lenze(*args); });
}

}  // namespace rheo::app
