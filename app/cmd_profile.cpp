#include <fmt/format.h>

#include <iostream>

#include "app/commands.hpp"
#include "daq/lenze/driver.hpp"
#include "daq/spider8/driver.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::app {
namespace {

void show_channel(const profile::Channel& c) {
  fmt::print("  {:<17} ch {:<2} {:<7} {:>6} mV/V range  {} {} at {} mV/V  ({})\n", c.role, c.amplifier_channel,
             profile::to_string(c.bridge), c.range_mV_per_V, c.nominal_value, c.unit, c.sensitivity_mV_per_V,
             c.transducer);
}

void show(const profile::RigProfile& p) {
  const auto& g = p.geometry;
  fmt::print("rig        {}{}\nname       {}\nreference  {}\nfile       {}\nsha256     {}\n", p.id,
             p.hypothetical ? " (hypothetical)" : "", p.name, p.reference, p.source_path, p.sha256);
  fmt::print("geometry   R_o {} mm, R_i {} mm, d {} mm, depth {} mm, L {} mm, W {} N\n", g.outer_radius_mm,
             g.inner_radius_mm, g.mean_diameter_mm, g.annulus_depth_mm, g.moment_arm_mm, g.plate_weight_N);
  const auto& a = p.amplifier;
  fmt::print("amplifier  {} on {} ({} baud, then {}), {} Hz, {} filter {} Hz\n", a.model, a.link.port, a.link.baud,
             a.operating_baud, a.sample_rate_hz, a.filter, a.filter_cutoff_hz);
  show_channel(p.normal_force);
  show_channel(p.tangential_force);
  show_channel(p.bed_height);
  const auto& d = p.drive;
  fmt::print("drive      {} on {} ({} baud {}{}{}), address {:02}\n", d.model, d.link.port, d.link.baud,
             d.link.data_bits, profile::to_string(d.link.parity).substr(0, 1), d.link.stop_bits, d.address);
  fmt::print(
      "  motor {} pole pairs, rated slip {} rpm at {} N m, gear ratio {}, max {} Hz, ramps {}/{} s, "
      "slip compensation {}, watchdog {} s\n",
      d.motor_pole_pairs, d.rated_slip_rpm, d.rated_torque_Nm, d.gear_ratio, d.max_frequency_hz, d.accel_time_s,
      d.decel_time_s, d.slip_compensation ? "on" : "off", d.watchdog_s);
  fmt::print("speed      {}-{} rpm, resolution {} rpm\n", p.speed.min_rpm, p.speed.max_rpm, p.speed.resolution_rpm);
  const auto& s = p.steady_state;
  fmt::print("steady     window {} s, drift <= max({} N, {}) unless beyond {} SE, sd <= max({} N, {}), dwell {}-{} s\n",
             s.window_s, s.max_drift_N, s.max_drift_rel, s.drift_z, s.max_sd_N, s.max_sd_rel, s.min_dwell_s,
             s.max_dwell_s);
}

}  // namespace

void add_profile_commands(CLI::App& rheo) {
  auto* cmd = rheo.add_subcommand("profile", "check or show a rig profile (hw-profiles/*.toml)");
  cmd->require_subcommand(1);
  static std::string file;
  auto* check = cmd->add_subcommand("check", "validate a rig profile; exit 1 with the file, key and problem");
  check->add_option("FILE", file, "profile file or rig id")->required();
  check->callback([] {
    auto p = profile::resolve_profile(file);
    // What the drivers make of it too: the amplifier's assumption overrides, the drive's codes.
    daq::spider8::DriverConfig::from_profile(p);
    daq::lenze::DriverConfig::from_profile(p.drive);
    fmt::print("{}: ok ({}, sha256 {})\n", p.source_path, p.id, p.sha256.substr(0, 16));
  });
  auto* show_cmd = cmd->add_subcommand("show", "print a rig profile as the program understands it");
  show_cmd->add_option("FILE", file, "profile file or rig id")->required();
  show_cmd->callback([] { show(profile::resolve_profile(file)); });
}

}  // namespace rheo::app
