// `rheo diagnose LOG...`: where the recordings and the simulation part, which left-out physics
// explains it, the model with its fitted parameters, and the fit before and after.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/commands.hpp"
#include "app/dem_confirmation.hpp"
#include "app/diagnose_curves.hpp"
#include "app/emulator_curve.hpp"
#include "app/emulator_file.hpp"
#include "core/version.hpp"
#include "diagnose/candidate.hpp"
#include "diagnose/diagnosis.hpp"
#include "forcelog/read.hpp"
#include "profile/rig_profile.hpp"
#include "reduction/visits.hpp"
#include "report/diagnosis_figure.hpp"
#include "report/gnuplot.hpp"
#include "report/visits.hpp"
#include "run/plan.hpp"
#include "store/forcelog_io.hpp"
#include "store/store.hpp"

namespace rheo::app {
namespace {

struct DiagnoseArgs {
  std::vector<std::string> logs, simulated;
  std::vector<std::int64_t> runs;
  std::string material, profile, json_path, report_dir, db_path, suggest_plan;
  std::string emulator, calibration;  // the baseline from the DEM emulator instead of DEM runs
  std::optional<int> dem_particles, dem_threads, dem_rates;
  std::optional<double> dem_strip_mm;
  std::uint64_t seed = 1;
  bool skip_unsteady = false, quiet = false, confirm_dem = false;
};

void write_text(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    return;
  }
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
  if (!out) throw std::runtime_error("error writing " + path);
}

// The measurement that would separate the candidates, as a plan `rheo plan check` accepts.
std::string suggested_plan(const diagnose::Diagnosis& d, const std::vector<forcelog::ForceLog>& logs,
                           const reduction::VisitTable& visits) {
  std::string kind = "repeat_reference";
  std::string why;
  for (const auto& id : d.effects) {
    const auto* c = diagnose::find_candidate(id);
    if (c && c->separating_plan() != "none") {
      kind = c->separating_plan();
      why = id + ": " + c->separating_measurement();
      break;
    }
  }
  std::vector<double> speeds;
  double delta = 0, sigma = 0;
  for (const auto& v : visits.visits) {
    if (std::find(speeds.begin(), speeds.end(), v.setpoint_rpm) == speeds.end()) speeds.push_back(v.setpoint_rpm);
    delta += v.delta_mm.mean;
    sigma += v.stresses.sigma_Pa;
  }
  std::sort(speeds.begin(), speeds.end());
  delta /= static_cast<double>(visits.visits.size());
  sigma /= static_cast<double>(visits.visits.size());
  std::string name, order = "up";
  double bed = std::round(delta * 10) / 10;
  int reps = 3;
  if (kind == "sigma_series") {
    name = fmt::format(
        "second normal stress: add a dead weight to the plate so that σ_n is about {:.0f} Pa (twice "
        "the recorded {:.0f} Pa), same speeds",
        2 * sigma, sigma);
  } else if (kind == "bed_heights") {
    bed = std::round(delta * 20) / 10;
    name = fmt::format("second bed height: {:.1f} mm instead of {:.1f} mm, same speeds", bed, delta);
  } else if (kind == "temperature") {
    name = "with a thermocouple in the bed (a temp_c channel), up and down, to see the band heat and cool";
    order = "up-down";
  } else if (kind == "tare_every_speed") {
    name = "a lifted-plate tare at every speed";
  } else {
    name = "up and down with three repetitions: time, strain and rate part";
    order = "up-down";
  }
  std::string speed_list;
  for (std::size_t k = 0; k < speeds.size(); ++k) speed_list += (k ? ", " : "") + fmt::format("{:g}", speeds[k]);
  const auto& log = logs.front();
  std::string text = fmt::format("# Suggested by rheo diagnose ({}): the measurement that would tell apart {}.\n",
                                 software_version(), fmt::join(d.effects, ", "));
  if (!why.empty()) text += "# " + why + "\n";
  text += "[plan]\n";
  text += fmt::format("name = \"{}\"\n", name);
  text += fmt::format("material = \"{}\"\n", log.material.empty() ? "unknown" : log.material);
  if (log.moisture_pct) text += fmt::format("moisture_pct = {:g}\n", *log.moisture_pct);
  text += "operator = \"\"\n\n[bed]\n";
  text += fmt::format("height_mm = {:.1f}\ntolerance_mm = 0.1\n\n[speeds]\n", bed);
  text += fmt::format("rpm = [{}]\norder = \"{}\"\nmin_dwell_s = 15\nmax_dwell_s = 120\nrecord_s = 20\n", speed_list,
                      order);
  text += "if_unsteady = \"continue\"\n\n[tare]\nmode = \"prompt\"\nrecord_s = 15\n\n[repetitions]\n";
  text += fmt::format("count = {}\n", reps);
  run::parse_plan(text, "the suggested plan");  // what it writes, `rheo plan check` accepts
  return text;
}

void print_summary(const diagnose::Diagnosis& d, std::ostream& out) {
  out << fmt::format("verdict: {}{}\n", d.verdict,
                     d.effects.empty() ? "" : " — " + fmt::format("{}", fmt::join(d.effects, ", ")));
  if (d.mismatch) out << "where: " << d.mismatch->text << "\n";
  for (const auto& [name, p] : d.parameters)
    out << fmt::format("  {:<24} {:.4g} [{:.4g}, {:.4g}] {}\n", name, p.value, p.ci95_low, p.ci95_high, p.unit);
  // Both RMSEs: without the fills' own offsets (what the curve alone explains) and with them (what
  // the model claims within each fill); an effect that explains structure within fills, like
  // heating over a fill's run, lowers the second and may raise the first.
  out << fmt::format("{:<10} {:>8} {:>10} {:>8} {:>9} {:>9} {:>12}\n", "fit", "RMSE", "in fills", "R²", "χ²_red", "BIC",
                     "held-out");
  for (const auto& [label, f] : {std::pair{"before", d.fit_before}, std::pair{"after", d.fit_after}})
    out << fmt::format("{:<10} {:>8.4f} {:>10.4f} {:>8.3f} {:>9.2f} {:>9.1f} {:>12.4f}\n", label, f.rmse,
                       f.rmse_with_fill_offsets, f.r_squared, f.chi2_red, f.bic, f.heldout_rmse);
  out << "candidates (ΔBIC, held-out RMSE):\n";
  for (const auto& c : d.candidates) {
    if (c.constrained)
      out << fmt::format("  {:<24} {:>8.1f} {:>9.4f}\n", c.id, c.delta_bic, c.heldout_rmse);
    else
      out << fmt::format("  {:<24} not testable here: {}\n", c.id, c.why_not);
  }
  out << "\n" << d.text << "\n";
  if (!d.separating_measurement.empty()) out << "to separate them: " << d.separating_measurement << "\n";
}

void run_diagnose(const DiagnoseArgs& args) {
  if (args.simulated.empty() && args.material.empty() && args.calibration.empty())
    throw std::runtime_error(
        "rheo diagnose: give the simulation: --simulated CURVE.json (from rheo simulate --json), "
        "--material FILE (rheo runs the DEM), or --emulator E with --material or --calibration");
  if (!args.emulator.empty() && args.material.empty() && args.calibration.empty())
    throw std::runtime_error(
        "rheo diagnose: --emulator needs the parameters: --calibration C.json (rheo calibrate "
        "--json) or --material FILE");
  if (!args.calibration.empty() && args.emulator.empty())
    throw std::runtime_error("rheo diagnose: --calibration needs --emulator E");
  if (args.logs.empty() && args.runs.empty())
    throw std::runtime_error("rheo diagnose: give force logs (LOG...) or stored runs (--run ID with --db)");
  if (!args.runs.empty() && args.db_path.empty()) throw std::runtime_error("rheo diagnose: --run needs --db");
  if (args.confirm_dem && args.material.empty())
    throw std::runtime_error(
        "rheo diagnose: --confirm-dem needs --material FILE (the DEM is run again with the named "
        "effect's contact part)");
  std::optional<store::Store> db;
  if (!args.db_path.empty()) db.emplace(store::Store::open(args.db_path));
  auto say = [&](const std::string& line) {
    if (!args.quiet) std::cerr << line << "\n";
  };

  std::vector<forcelog::ForceLog> logs;
  forcelog::ReadOptions read_options;
  read_options.check_rig = args.profile.empty();
  for (const auto& path : args.logs) logs.push_back(forcelog::read_forcelog(path, read_options));
  for (const auto run : args.runs) {
    logs.push_back(store::export_forcelog(*db, run));
    logs.back().source = fmt::format("{} run {}", args.db_path, run);
  }
  std::vector<profile::RigProfile> rigs;
  for (const auto& log : logs) rigs.push_back(profile::resolve_profile(args.profile.empty() ? log.rig : args.profile));
  for (std::size_t k = 1; k < logs.size(); ++k)
    if (rigs[k].id != rigs[0].id)
      throw std::runtime_error(
          fmt::format("{}: recorded on rig '{}', but {} on '{}': diagnose logs of one rig together", logs[k].source,
                      rigs[k].id, logs[0].source, rigs[0].id));
  reduction::ReduceOptions reduce_options;
  reduce_options.skip_unsteady = args.skip_unsteady;
  diagnose::DiagnosisInput input;
  input.visits = reduction::reduce_visits(logs, rigs, reduce_options);
  input.rigs = rigs;
  input.seed = args.seed;
  for (const auto& log : logs) {
    input.log_sources.push_back(log.source);
    if (const auto* after = log.find_metadata("moisture_after_pct"))
      input.log_metadata_moisture_after[log.source] = *after;
  }
  if (input.visits.visits.empty())
    throw std::runtime_error(fmt::format("{}: no work segment with a steady window to diagnose", logs.front().source));

  DemRequest dem_base;  // the DEM strip of --material, for the baseline and the confirmation
  dem_base.material_file = args.material;
  dem_base.profile = rigs.front().source_path.empty() ? rigs.front().id : rigs.front().source_path;
  dem_base.particles = args.dem_particles;
  dem_base.threads = args.dem_threads;
  dem_base.strip_length_mm = args.dem_strip_mm;
  if (args.dem_rates) dem_base.rates = std::max(3, *args.dem_rates);
  input.curves = curves_from_files(args.simulated);
  if (input.curves.empty() && !args.emulator.empty()) {
    // The emulator at the calibrated (or the material file's) parameters, at the recordings' median
    // normal stress over their rate range mapped to it: a curve like a --simulated one.
    const auto e = read_emulator(args.emulator);
    std::vector<double> sigma;
    for (const auto& v : input.visits.visits) sigma.push_back(v.stresses.sigma_Pa);
    std::nth_element(sigma.begin(), sigma.begin() + static_cast<long>(sigma.size() / 2), sigma.end());
    EmulatorCurveRequest request;
    request.parameters = e.fixed_parameters();
    for (const auto& [k, v] : args.calibration.empty() ? parameters_from_material(args.material)
                                                       : parameters_from_calibration(args.calibration))
      request.parameters[k] = v;
    request.sigma_Pa = sigma[sigma.size() / 2];
    request.rate_low_per_s = 1e300;
    request.rate_high_per_s = 0;
    for (const auto& v : input.visits.visits) {
      const double g = v.stresses.gamma_dot_per_s * std::sqrt(request.sigma_Pa / v.stresses.sigma_Pa);
      request.rate_low_per_s = std::min(request.rate_low_per_s, g);
      request.rate_high_per_s = std::max(request.rate_high_per_s, g);
    }
    std::string at;
    for (const auto& [k, v] : request.parameters) at += fmt::format("{}{}={:g}", at.empty() ? "" : " ", k, v);
    const std::string source = fmt::format("emulator {} at {}", args.emulator, at);
    say("rheo diagnose: the baseline from the " + source);
    input.curves.push_back(emulator_curve(e, request, source));
  }
  if (input.curves.empty()) {
    // The DEM at the recordings' median normal stress, over their rate range mapped to it.
    std::vector<double> sigma;
    for (const auto& v : input.visits.visits) sigma.push_back(v.stresses.sigma_Pa);
    std::nth_element(sigma.begin(), sigma.begin() + static_cast<long>(sigma.size() / 2), sigma.end());
    DemRequest request = dem_base;
    request.sigma_Pa = sigma[sigma.size() / 2];
    request.rate_low_per_s = 1e300;
    request.rate_high_per_s = 0;
    for (const auto& v : input.visits.visits) {
      const double g = v.stresses.gamma_dot_per_s * std::sqrt(request.sigma_Pa / v.stresses.sigma_Pa);
      request.rate_low_per_s = std::min(request.rate_low_per_s, g);
      request.rate_high_per_s = std::max(request.rate_high_per_s, g);
    }
    input.curves.push_back(dem_curve(request, db ? &*db : nullptr, say));
  }

  const diagnose::Diagnosis d = diagnose::diagnose(input);
  nlohmann::json j = diagnose::to_json(d);
  j["inputs"] = {{"logs", input.log_sources},
                 {"simulated", args.simulated},
                 {"material", args.material},
                 {"emulator", args.emulator},
                 {"calibration", args.calibration}};
  j["software_version"] = software_version();
  std::optional<DemConfirmation> confirmation;
  if (args.confirm_dem) {
    confirmation = confirm_with_dem(d, input.visits, dem_base, db ? &*db : nullptr, say);
    j["dem_confirmation"] = to_json(*confirmation);
  }

  const bool stdout_taken = args.json_path == "-";
  if (!args.quiet) print_summary(d, stdout_taken ? std::cerr : std::cout);
  if (!args.quiet && confirmation) {
    auto& out = stdout_taken ? std::cerr : std::cout;
    if (!confirmation->part.empty()) {
      out << fmt::format("\n{:<18} {:>8} {:>8} {:>10}\n", "DEM confirmation", "RMSE", "R²", "raw RMSE");
      out << fmt::format("{:<18} {:>8.4f} {:>8.3f} {:>10.4f}\n", "DEM", confirmation->before.rmse,
                         confirmation->before.r_squared, confirmation->before.rmse_raw);
      out << fmt::format("{:<18} {:>8.4f} {:>8.3f} {:>10.4f}\n", "DEM + " + confirmation->part,
                         confirmation->after.rmse, confirmation->after.r_squared, confirmation->after.rmse_raw);
    }
    out << "\n" << confirmation->text << "\n";
  }
  if (!args.json_path.empty()) write_text(args.json_path, j.dump(2) + "\n");
  if (!args.report_dir.empty()) {
    const std::filesystem::path dir(args.report_dir);
    std::filesystem::create_directories(dir);
    write_text((dir / "diagnosis.json").string(), j.dump(2) + "\n");
    std::ofstream csv(dir / "visits.csv");
    report::write_visits_csv(input.visits, csv);
    std::vector<std::string> names;
    for (const auto& log : logs) names.push_back(std::filesystem::path(log.source).filename().string());
    try {
      std::optional<report::DemOverlay> overlay;
      if (confirmation && !confirmation->part.empty())
        overlay = report::DemOverlay{confirmation->part, confirmation->before.fitted, confirmation->after.fitted};
      const auto files =
          report::draw_figure(report::diagnosis_figure(d, names, overlay ? &*overlay : nullptr), dir / "diagnosis");
      say(fmt::format("rheo diagnose: report in {}: diagnosis.json, visits.csv, {}, {}", dir.string(),
                      files.png.filename().string(), files.svg.filename().string()));
    } catch (const std::exception& e) {
      std::cerr << "rheo: warning: no figure: " << e.what() << "\n";
    }
  }
  if (!args.suggest_plan.empty()) {
    if (d.verdict != "unidentifiable") {
      say("rheo diagnose: no plan suggested: the verdict is " + d.verdict + ", nothing to separate");
    } else {
      write_text(args.suggest_plan, suggested_plan(d, logs, input.visits));
      say("rheo diagnose: the separating measurement is in " + args.suggest_plan + " (rheo plan check, rheo dryrun)");
    }
  }
  if (db) {
    store::DiagnosisRecord rec;
    if (args.runs.size() == 1) rec.run = args.runs.front();
    nlohmann::json parameters = {{"logs", input.log_sources},
                                 {"simulated", args.simulated},
                                 {"material", args.material},
                                 {"seed", args.seed},
                                 {"profile", rigs.front().id}};
    rec.parameters_json = parameters.dump();
    rec.report_json = j.dump();
    const auto id = db->add_diagnosis(rec);
    say(fmt::format("rheo diagnose: stored diagnosis {} in {}", id, args.db_path));
  }
}

}  // namespace

void add_diagnose_command(CLI::App& rheo) {
  static DiagnoseArgs args;
  auto* cmd = rheo.add_subcommand("diagnose",
                                  "where recordings and the simulation part, which left-out physics explains it, "
                                  "and the fit before and after");
  cmd->add_option("LOG", args.logs, "force logs (rheo-forcelog/1) of one rig");
  cmd->add_option("--run", args.runs, "stored runs (with --db) instead of, or beside, log files");
  cmd->add_option("--simulated", args.simulated, "simulated curves (rheo simulate --json): one, or one per log");
  cmd->add_option("--material", args.material, "material file: rheo runs the DEM itself (cached in --db)");
  cmd->add_option("--emulator", args.emulator,
                  "DEM emulator (rheo emulator build): the baseline from it, at --calibration's or --material's "
                  "parameters, instead of DEM runs");
  cmd->add_option("--calibration", args.calibration, "parameters for --emulator: the JSON of rheo calibrate --json");
  cmd->add_option("--profile", args.profile, "rig profile (file or id) instead of the logs' `rig`");
  cmd->add_option("--json", args.json_path, "write the diagnosis as JSON ('-' = standard output)");
  cmd->add_option("--report", args.report_dir, "folder for diagnosis.json, visits.csv and the figure (PNG, SVG)");
  cmd->add_option("--db", args.db_path, "SQLite store: stored runs, the DEM cache, and the diagnosis with provenance");
  cmd->add_option("--suggest-plan", args.suggest_plan,
                  "when the verdict is unidentifiable, write the separating measurement as a test plan");
  cmd->add_option("--seed", args.seed, "seed of the fits' multiple starts");
  cmd->add_option("--dem-particles", args.dem_particles, "grains of the DEM strip (with --material)");
  cmd->add_option("--dem-threads", args.dem_threads, "threads of the DEM (with --material)");
  cmd->add_option("--dem-strip-mm", args.dem_strip_mm,
                  "length of the DEM strip (with --material; default a tenth of the annulus)");
  cmd->add_option("--dem-rates", args.dem_rates, "how many rates the DEM simulates (with --material; default 6)");
  cmd->add_flag("--confirm-dem", args.confirm_dem,
                "re-run the DEM of --material with the named effect's contact part at the fitted parameters and "
                "report its fit to the recording before and after (cached in --db)");
  cmd->add_flag("--skip-unsteady", args.skip_unsteady, "leave out segments that never settle, instead of failing");
  cmd->add_flag("-q,--quiet", args.quiet, "print nothing but errors (and the JSON with --json -)");
  cmd->callback([] { run_diagnose(args); });
}

}  // namespace rheo::app
