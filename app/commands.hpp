#pragma once
// Each file app/cmd_*.cpp adds one family of subcommands to the `rheo` command line.
#include <CLI/CLI.hpp>

namespace rheo::app {
void add_profile_commands(CLI::App& rheo);
void add_reduce_command(CLI::App& rheo);
void add_store_commands(CLI::App& rheo);  // `rheo import`, `rheo export`, `rheo runs`
void add_run_commands(CLI::App& rheo);    // `rheo plan check`, `rheo dryrun`, `rheo acquire`
void add_spider8_commands(CLI::App& rheo);
void add_lenze_commands(CLI::App& rheo);
// `rheo serve spider8|lenze`: simulated devices served on a pty or TCP port.
void add_serve_spider8_command(CLI::App& serve);
void add_serve_lenze_command(CLI::App& serve);
void add_simulate_commands(CLI::App& rheo);  // `rheo simulate`, `rheo compare`
void add_live_demo_command(CLI::App& rheo);  // `rheo live-demo`
void add_diagnose_command(CLI::App& rheo);   // `rheo diagnose`
void add_prove_commands(CLI::App& rheo);     // `rheo prove make`
void add_emulator_commands(CLI::App& rheo);  // `rheo emulator build|check|suggest`
void add_calibrate_command(CLI::App& rheo);  // `rheo calibrate`
void add_sweep_commands(CLI::App& rheo);     // `rheo sweep`, `rheo store merge`
}  // namespace rheo::app
