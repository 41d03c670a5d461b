// rheo: the command line of the powder rheometer. Errors go to standard error and give a
// non-zero exit status; results go to standard output or the files named.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>

#include "app/commands.hpp"
#include "core/version.hpp"

int main(int argc, char** argv) {
  CLI::App rheo{"rheo: annular shear-cell powder rheometer — acquisition, reduction, DEM"};
  rheo.set_version_flag("--version", rheo::software_version());
  rheo.require_subcommand(1);

  rheo::app::add_profile_commands(rheo);
  rheo::app::add_reduce_command(rheo);
  rheo::app::add_store_commands(rheo);
  rheo::app::add_run_commands(rheo);
  rheo::app::add_spider8_commands(rheo);
  rheo::app::add_lenze_commands(rheo);
  // `serve`, not `sim`: `rheo simulate` is the DEM; these serve a simulated device.
  auto* serve = rheo.add_subcommand("serve", "serve a simulated device (SPIDER8, Lenze) on a pty or TCP port");
  serve->require_subcommand(1);
  rheo::app::add_serve_spider8_command(*serve);
  rheo::app::add_serve_lenze_command(*serve);
  // The old name, hidden: says where the command went instead of a puzzling parse error.
  auto* renamed = rheo.add_subcommand("sim", "")->group("");
  renamed->allow_extras();
  renamed->callback(
      [] { throw std::runtime_error("`rheo sim` is now `rheo serve spider8|lenze` (`rheo simulate` is the DEM)"); });
  rheo::app::add_simulate_commands(rheo);
  rheo::app::add_live_demo_command(rheo);
  rheo::app::add_diagnose_command(rheo);
  rheo::app::add_prove_commands(rheo);
  rheo::app::add_emulator_commands(rheo);
  rheo::app::add_calibrate_command(rheo);
  rheo::app::add_sweep_commands(rheo);

  try {
    rheo.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return rheo.exit(e);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::cerr << "rheo: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
