// `rheo simulate`: the bundled 2D DEM engine's prediction of the tau/sigma curve; and
// `rheo compare MEASURED SIMULATED`: a reduced measurement beside a simulation (Fig. 9).
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "profile/rig_profile.hpp"
#include "sim/compare.hpp"
#include "sim/config_options.hpp"
#include "sim/curve.hpp"
#include "sim/figure.hpp"
#include "sim/lammps_input.hpp"
#include "sim/material_file.hpp"
#include "store/store.hpp"

namespace rheo::app {
namespace {

struct SimulateArgs {
  std::string profile = "opalinski-2016";
  std::string material_file;
  std::vector<double> rates{6, 20, 50, 75, 100, 125, 150, 190, 225, 260, 300, 375};
  std::string json_path, plot_path, db_path, lammps_dir, lammps_like;
  std::optional<std::uint64_t> steps;
  bool quiet = false;
  // Overrides of the file, by option name (sim/config_options.hpp, shared with `rheo sweep`).
  sim::ConfigOverrides overrides;
};

sim::SimulationConfig build_config(const SimulateArgs& args, std::string& source, profile::RigProfile& rig) {
  sim::SimulationConfig config;
  rig = profile::resolve_profile(args.profile);
  source = "command line";
  if (!args.material_file.empty()) {
    sim::apply_material_file(args.material_file, config);
    source = args.material_file + " and the command line";
  }
  sim::apply_overrides(args.overrides, config, "command line");
  // One tenth of the annulus (the paper's strip): pi d_mean / 10 of the rig's mean diameter.
  if (config.cell.strip_length_mm <= 0) config.cell.strip_length_mm = M_PI * rig.geometry.mean_diameter_mm / 10;
  for (std::size_t k = 0; k < args.rates.size(); ++k)
    if (!(args.rates[k] > 0) || !std::isfinite(args.rates[k]))
      throw InputError(
          {"command line", 0, "--rates"},
          fmt::format("expected positive shear rates in 1/s, got {} at position {}", args.rates[k], k + 1));
  if (args.rates.empty()) throw InputError({"command line", 0, "--rates"}, "expected at least one rate");
  sim::validate(config, source);
  return config;
}

void write_json(const std::string& path, const nlohmann::json& j) {
  if (path == "-") {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("error writing " + path);
}

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError({path, 0, ""}, "cannot open the file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError({path, 0, ""}, std::string("not valid JSON: ") + e.what());
  }
}

// The steps each rate took in a run of ours (`rheo simulate --json`), for a LAMMPS input that
// drops and records exactly the same strains; empty when no file is given.
std::vector<sim::RateSteps> read_rate_steps(const std::string& path, const std::vector<double>& rates) {
  if (path.empty()) return {};
  const auto j = read_json_file(path);
  if (!j.contains("points") || !j["points"].is_array())
    throw InputError({path, 0, "points"}, "expected the \"points\" array of rheo simulate --json");
  const auto& points = j["points"];
  if (points.size() != rates.size())
    throw InputError({path, 0, "points"},
                     fmt::format("expected {} points (one per --rates value), got {}", rates.size(), points.size()));
  std::vector<sim::RateSteps> steps;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& p = points[k];
    const std::string field = fmt::format("points[{}]", k);
    if (!p.contains("gamma_dot_per_s") || !p["gamma_dot_per_s"].is_number() ||
        std::abs(p["gamma_dot_per_s"].get<double>() - rates[k]) > 1e-9 * rates[k])
      throw InputError({path, 0, field + ".gamma_dot_per_s"}, fmt::format("expected the rate {} 1/s", rates[k]));
    if (!p.contains("transient_steps") || !p["transient_steps"].is_number_unsigned() || !p.contains("steps") ||
        !p["steps"].is_number_unsigned())
      throw InputError({path, 0, field},
                       "expected transient_steps and steps (a curve written by this version of rheo simulate)");
    sim::RateSteps r{p["transient_steps"].get<std::uint64_t>(), p["steps"].get<std::uint64_t>()};
    if (r.total <= r.transient)
      throw InputError({path, 0, field + ".steps"}, "expected more steps than transient_steps");
    steps.push_back(r);
  }
  return steps;
}

void run_simulate(const SimulateArgs& args) {
  std::string source;
  profile::RigProfile rig;
  const sim::SimulationConfig config = build_config(args, source, rig);
  const double kappa = sim::stiffness_number(config.material, config.numerics, config.cell.normal_stress_Pa);
  std::optional<store::Store> db;
  if (!args.db_path.empty()) db.emplace(store::Store::open(args.db_path));  // fail before the work
  auto say = [&](const std::string& line) {
    if (!args.quiet) std::cerr << line << "\n";
  };
  if (kappa < config.numerics.kappa_min)
    std::cerr << fmt::format(
        "rheo: warning: kappa = {:.0f} is below the rigid limit {:.0f} (--force given): "
        "the curve may depend on the stiffness\n",
        kappa, config.numerics.kappa_min);
  if (!args.lammps_dir.empty()) {
    sim::ShearCell cell(config, source);
    cell.settle();
    cell.compact();
    const auto files = sim::write_lammps_inputs(args.lammps_dir, cell, args.rates, 2000,
                                                read_rate_steps(args.lammps_like, args.rates));
    for (const auto& f : files) std::cout << f << "\n";
    return;
  }
  if (args.steps) {
    sim::ShearCell cell(config, source);
    cell.settle();
    cell.compact();
    const auto timing = cell.run_steps(args.rates.front(), *args.steps);
    const double wall_s = timing.wall_s;
    const auto particles = cell.flow_particles() + cell.wall_particles();
    const double rate = static_cast<double>(*args.steps) * static_cast<double>(particles) / wall_s;
    const double per_cpu_s = static_cast<double>(*args.steps) * static_cast<double>(particles) / timing.cpu_s;
    nlohmann::json j = {{"steps", *args.steps},
                        {"wall_s", wall_s},
                        {"particle_steps_per_s", rate},
                        {"cpu_s", timing.cpu_s},
                        {"particle_steps_per_cpu_s", per_cpu_s},
                        {"particles", particles},
                        {"flow_particles", cell.flow_particles()},
                        {"threads", config.numerics.threads},
                        {"simd", sim::to_string(cell.dem().simd())},
                        {"kappa", kappa},
                        {"time_step_s", cell.time_step_s()},
                        {"gamma_dot_per_s", args.rates.front()},
                        {"software_version", software_version()}};
    std::cout << fmt::format(
        "{} steps of {} particles in {:.3f} s wall, {:.3f} s CPU: {:.4g} particle-steps/s "
        "({:.4g} per CPU second) on {} thread(s), contact kernel {}\n",
        *args.steps, particles, wall_s, timing.cpu_s, rate, per_cpu_s, config.numerics.threads,
        sim::to_string(cell.dem().simd()));
    if (!args.json_path.empty()) write_json(args.json_path, j);
    return;
  }
  say(fmt::format("rheo simulate: {} grains on a {:.2f} mm strip, kappa = {:.0f} (stiffness scale {:g}), seed {}",
                  config.cell.particles, config.cell.strip_length_mm, kappa, config.numerics.stiffness_scale,
                  config.numerics.seed));
  const sim::Curve curve = sim::run_curve(config, args.rates, say);
  std::cout << fmt::format("# DEM 2D shear cell, {} ({}), kappa = {:.0f}, dt = {:.3g} s ({}), seed {}\n", rig.id,
                           software_version(), curve.kappa, curve.time_step_s, curve.limiting_part,
                           config.numerics.seed);
  // "± SE": the standard error of tau/sigma from blocking the recording window (sim/block_average.hpp);
  // "blocks" its effective number of independent blocks, marked * where the blocking criterion did
  // not hold (the SE is then a lower bound).
  const bool target = config.protocol.target_se > 0;
  std::cout << fmt::format("{:>10} {:>8} {:>8} {:>7} {:>10} {:>10} {:>7} {:>9} {:>8} {:>6} {:>9} {}{}\n", "rate_1/s",
                           "tau/sig", "± SE", "blocks", "sigma_Pa", "tau_Pa", "phi", "I", "band_mm", "Z", "steps",
                           "steady", target ? " SE_target" : "");
  for (const auto& p : curve.points)
    std::cout << fmt::format(
        "{:>10.4g} {:>8.4f} {:>8.4f} {:>6}{} {:>10.1f} {:>10.1f} {:>7.4f} {:>9.3g} {:>8.3f} {:>6.2f} "
        "{:>9} {}{}\n",
        p.gamma_dot_per_s, p.ratio, p.ratio_se, p.independent_blocks, p.se_plateau ? " " : "*", p.sigma_Pa, p.tau_Pa,
        p.solid_fraction, p.inertial_number, p.band_width_mm, p.coordination, p.steps, p.steady ? "yes" : "NO",
        target ? (p.target_se_met ? " met" : " NOT met (max-strain)") : "");
  std::cout << fmt::format("# preparation {:.1f} s, shear {:.1f} s (wall clock, {} thread(s))\n",
                           curve.preparation_wall_s, curve.shear_wall_s, config.numerics.threads);
  nlohmann::json j = sim::curve_json(config, curve);
  j["software_version"] = software_version();
  j["profile"] = rig.id;
  j["profile_sha256"] = rig.sha256;
  if (!args.json_path.empty()) write_json(args.json_path, j);
  if (!args.plot_path.empty())
    for (const auto& f : sim::plot_simulated_curve(args.plot_path, curve.points, "DEM 2D shear cell, " + rig.id))
      say("wrote " + f);
  if (db) {
    store::SimulationRecord record;
    record.kind = "dem-shear-cell-2d";
    record.parameters_json = sim::parameters_json(config).dump();
    record.seed = static_cast<std::int64_t>(config.numerics.seed);
    record.result_json = j.dump();
    record.profile_sha256 = rig.sha256;
    record.software_version = software_version();
    const auto id = db->add_simulation(record);
    say(fmt::format("stored as simulation {} in {}", id, args.db_path));
  }
}

void run_compare(const std::string& measured_path, const std::string& simulated_path, const std::string& plot) {
  const auto measured = sim::measured_points(read_json_file(measured_path), measured_path);
  const auto simulated = sim::simulated_points(read_json_file(simulated_path), simulated_path);
  const auto c = sim::compare(measured, simulated);
  std::cout << fmt::format("{:>12} {:>8} {:>10} {:>10} {:>10} {:>10}\n", "material", "moist_%", "rate_1/s", "measured",
                           "simulated", "residual");
  for (const auto& p : c.points)
    std::cout << fmt::format("{:>12} {:>8.1f} {:>10.4g} {:>10.4f} {:>10.4f} {:>+10.4f}\n", p.measured.material,
                             p.measured.moisture_pct, p.measured.gamma_dot_per_s, p.measured.ratio, p.simulated_ratio,
                             p.residual);
  std::cout << fmt::format("R^2 = {:.4f}, RMSE = {:.4f} over {} points ({} outside the simulated rates, left out)\n",
                           c.r_squared, c.rmse, c.points.size(), c.outside_range);
  if (c.points.empty()) throw std::runtime_error("no measured rate lies inside the simulated range");
  if (!plot.empty())
    for (const auto& f : sim::plot_comparison(plot, measured, simulated, c)) std::cerr << "wrote " << f << "\n";
}

}  // namespace

void add_simulate_commands(CLI::App& rheo) {
  auto args = std::make_shared<SimulateArgs>();
  auto* simulate = rheo.add_subcommand("simulate", "predict the tau/sigma curve with the bundled 2D DEM shear cell");
  simulate->add_option("--profile", args->profile, "rig profile (file or id) for the strip length")
      ->capture_default_str();
  simulate->add_option("--material", args->material_file, "TOML material file (sim/materials/)");
  simulate->add_option("--rates", args->rates, "nominal shear rates, 1/s (v_x / gap)")
      ->delimiter(',')
      ->capture_default_str();
  simulate->add_option("--json", args->json_path, "write the curve (or the benchmark) as JSON; - = stdout");
  simulate->add_option("--plot", args->plot_path, "write the curve as a gnuplot figure (PNG and SVG)");
  simulate->add_option("--db", args->db_path, "store the run (parameters, seed, software version) in this database");
  simulate->add_option("--steps", args->steps, "benchmark: exactly N shear steps at the first rate after preparation");
  simulate->add_option("--lammps", args->lammps_dir,
                       "write LAMMPS inputs of the prepared strip into this folder and stop");
  simulate->add_option("--lammps-like", args->lammps_like,
                       "with --lammps: run each rate for exactly the steps of this run of ours (its --json), spin-up "
                       "included");
  simulate->add_option("--kappa", args->overrides.kappa, "choose the stiffness scale that gives this kappa");
  simulate->add_option("--target-se", args->overrides.target_se,
                       "continue each rate (beyond the steady criterion) until the relative standard error of "
                       "tau/sigma is below this, up to --max-strain; e.g. 0.01");
  simulate->add_option("--particles", args->overrides.particles, "number of flowing grains");
  simulate->add_option("--seed", args->overrides.seed, "random seed (recorded)");
  simulate->add_option("--threads", args->overrides.threads, "OpenMP threads");
  simulate->add_option("--simd", args->overrides.simd,
                       "the contact kernel's instruction set: auto (the widest this CPU has) | baseline | avx2 | "
                       "avx512; every one gives the same results bit for bit");
  simulate->add_option("--steady-count", args->overrides.steady_count, "successive values that must agree (paper: 10)");
  simulate->add_option("--rolling-model", args->overrides.rolling_model, "eq16 | ai_a | ai_c | none");
  simulate->add_option("--spin-up", args->overrides.spin_up,
                       "entering a rate: rescale (grains' velocities scaled to the new wall speed) | none");
  simulate
      ->add_option_function<std::vector<std::string>>(
          "--extra-parts", [args](const std::vector<std::string>& names) { args->overrides.extra_parts = names; },
          "contact parts added to the law (replaces the file's list), e.g. capillary_willett,bridge_viscous,"
          "friction_rate,softening")
      ->delimiter(',');
  simulate->add_flag("--force", args->overrides.force, "accept a stiffness scale below the rigid limit");
  simulate->add_flag("--quiet", args->quiet, "no progress lines");
  for (const auto& option : sim::number_options()) {
    simulate->add_option_function<double>(
        option.name, [args, name = std::string(option.name)](const double& v) { args->overrides.numbers[name] = v; },
        option.help);
  }
  simulate->callback([args] { run_simulate(*args); });

  auto measured = std::make_shared<std::string>();
  auto simulated = std::make_shared<std::string>();
  auto plot = std::make_shared<std::string>();
  auto* compare = rheo.add_subcommand("compare", "a reduced measurement beside a DEM curve, with R^2 and RMSE");
  compare->add_option("MEASURED", *measured, "JSON of `rheo reduce --json`")->required();
  compare->add_option("SIMULATED", *simulated, "JSON of `rheo simulate --json`")->required();
  compare->add_option("--plot", *plot, "figure after the paper's Fig. 9 (PNG and SVG)");
  compare->callback([measured, simulated, plot] { run_compare(*measured, *simulated, *plot); });
}

}  // namespace rheo::app
