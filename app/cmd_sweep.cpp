// `rheo sweep`: DEM runs over a design of free parameters, stored one by one, resumable, spread
// over MPI ranks when started by mpirun (docs/sweep.md), the design read from a file (--design)
// or suggested by an emulator where it is least sure (--refine); and `rheo store merge`: the
// shards of a sweep run as separate jobs joined into one store.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>

#include "app/commands.hpp"
#include "app/emulator_file.hpp"
#include "core/sha256.hpp"
#include "emulator/suggest.hpp"
#include "profile/rig_profile.hpp"
#include "store/store.hpp"
#include "sweep/design.hpp"
#include "sweep/merge.hpp"
#include "sweep/plan.hpp"
#include "sweep/ranks.hpp"
#include "sweep/runner.hpp"

namespace rheo::app {
namespace {

struct SweepArgs {
  std::string material_file, design_file, db_path;
  std::string refine_file;  // an emulator: the design is its suggestion of `runs` parameter sets
  int runs = 0;
  std::uint64_t refine_seed = 1;
  std::string profile = "opalinski-2016";
  std::optional<int> threads;
  bool quiet = false, list = false;
};

// The design of `--refine E.json --runs K --refine-seed S`: what `rheo emulator suggest E.json
// --runs K --seed S` would write, made in memory on every rank (it is deterministic), so that
// every rank plans from the same text while rank 0 alone writes it beside the store.
struct Refinement {
  std::string path;  // <db without extension>-refine-<K>-<S>.toml
  std::string text;
  std::size_t points = 0;
  double least_sd = 0, most_sd = 0;                      // mean predictive SD of tau/sigma at the points
  double particle_d_mm = 0, particle_density_kg_m3 = 0;  // of the emulator's training grains
  std::map<std::string, double> fixed;                   // parameters its training runs did not vary
};

Refinement suggest_refinement(const SweepArgs& a) {
  if (a.runs < 1) throw std::runtime_error(fmt::format("--runs: expected at least 1 run to add, got {}", a.runs));
  const auto e = read_emulator(a.refine_file);
  emulator::SuggestOptions options;
  options.runs = a.runs;
  options.seed = a.refine_seed;
  const auto points = emulator::suggest_points(e, options);
  Refinement r;
  auto stem = std::filesystem::path(a.db_path.empty() ? a.refine_file : a.db_path);
  stem.replace_extension();
  r.path = fmt::format("{}-refine-{}-{}.toml", stem.string(), a.runs, a.refine_seed);
  r.text = emulator::suggested_design_toml(e, a.refine_file, options, points);
  r.points = points.size();
  r.particle_d_mm = e.particle_d_mm;
  r.particle_density_kg_m3 = e.particle_density_kg_m3;
  for (const auto& [name, value] : e.fixed_parameters())
    if (name != "normal-stress-Pa") r.fixed[name] = value;  // the design sets sigma_n
  if (!points.empty()) {
    r.least_sd = points.back().ratio_sd;
    r.most_sd = points.front().ratio_sd;
  }
  return r;
}

// The suggestion holds the free parameters and the numerics, not the material: that comes from
// --material. Runs of other grains, or of another value of a parameter the training runs held
// fixed, would teach the emulator nothing (and `rheo emulator build` refuses a store of two
// grains), so they are refused before any work.
void check_training_material(const Refinement& r, const sweep::Plan& plan, const SweepArgs& a) {
  if (plan.runs.empty()) return;
  const auto& config = plan.runs.front().config;
  const double d = config.cell.diameter_mean_mm, rho = config.material.density_kg_m3;
  if (r.particle_d_mm > 0 && r.particle_density_kg_m3 > 0 &&
      (std::abs(d - r.particle_d_mm) > 1e-9 * r.particle_d_mm ||
       std::abs(rho - r.particle_density_kg_m3) > 1e-9 * r.particle_density_kg_m3))
    throw std::runtime_error(fmt::format(
        "{} was trained on grains of d {} mm and rho {} kg/m3, but {} gives d {} mm and rho {} kg/m3: give "
        "--material the material file of its training runs",
        a.refine_file, r.particle_d_mm, r.particle_density_kg_m3,
        a.material_file.empty() ? "the built-in material (no --material)" : "--material " + a.material_file, d, rho));
  // A parameter the training runs held fixed (e.g. damping) is not in the suggestion.
  const auto& parameters = plan.runs.front().parameters;
  for (const auto& [name, value] : r.fixed) {
    std::optional<double> run_value;
    for (const char* section : {"material", "cell"})
      if (parameters.contains(section) && parameters[section].contains(name) && parameters[section][name].is_number())
        run_value = parameters[section][name].get<double>();
    if (run_value && std::abs(*run_value - value) > 1e-9 * std::max(1.0, std::abs(value)))
      throw std::runtime_error(fmt::format(
          "{} was trained with {} = {} in every run, but {} gives {} = {}: give --material the "
          "material file of its training runs",
          a.refine_file, name, value,
          a.material_file.empty() ? "the built-in material (no --material)" : "--material " + a.material_file, name,
          *run_value));
  }
}

void write_refinement(const Refinement& r) {
  std::ofstream out(r.path, std::ios::binary);
  out << r.text;
  out.close();
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write the suggested design", r.path));
}

// Every rank plans the sweep itself from the same files; this fingerprint shows they agree.
std::string plan_fingerprint(const sweep::Plan& plan) {
  std::string text = plan.design.sha256;
  for (const auto& run : plan.runs) text += "\n" + run.identity;
  return sha256_hex(text);
}

void print_plan(const sweep::Plan& plan, const store::Store* db) {
  std::vector<bool> stored(plan.runs.size(), false);
  if (db) {
    std::vector<bool> todo(plan.runs.size(), false);
    for (const auto index : sweep::runs_to_do(plan, *db)) todo[index] = true;
    for (std::size_t k = 0; k < todo.size(); ++k) stored[k] = !todo[k];
  }
  const auto& d = plan.design;
  std::cout << fmt::format("# sweep {} ({} design, {} points, design sha256 {})\n", d.name, sweep::to_string(d.kind),
                           d.point_count, d.sha256);
  std::cout << fmt::format("{:>5} {:>5}", "run", "point");
  for (const auto& p : d.free) std::cout << fmt::format(" {:>12}", p.name);
  std::cout << fmt::format(" {:>10} {:>8} {:>8}{}\n", "sigma_Pa", "seed", "kappa", db ? "  stored" : "");
  for (const auto& run : plan.runs) {
    std::cout << fmt::format("{:>5} {:>5}", run.index + 1, run.point + 1);
    for (const double v : run.free_values) std::cout << fmt::format(" {:>12.6g}", v);
    const double kappa = sim::stiffness_number(run.config.material, run.config.numerics, run.normal_stress_Pa);
    std::cout << fmt::format(" {:>10.6g} {:>8} {:>8.0f}{}\n", run.normal_stress_Pa, run.dem_seed, kappa,
                             db ? (stored[run.index] ? "  yes" : "  no") : "");
  }
}

void run_sweep_command(const SweepArgs& a) {
  sweep::RankSession ranks;
  const bool root = ranks.rank() == 0;
  std::optional<sweep::Plan> plan;
  std::optional<store::Store> db;
  sweep::Provenance provenance;
  std::string error;
  try {
    if (a.design_file.empty() && a.refine_file.empty())
      throw std::runtime_error("expected --design D.toml or --refine E.json --runs K (which runs to do)");
    if (a.db_path.empty() && !a.list) throw std::runtime_error("--db is required (the store the runs go to)");
    const auto rig = profile::resolve_profile(a.profile);
    provenance = {rig.id, rig.sha256};
    std::optional<Refinement> refinement;
    if (!a.refine_file.empty()) refinement = suggest_refinement(a);
    const auto design =
        refinement ? sweep::parse_design(refinement->text, refinement->path) : sweep::read_design_file(a.design_file);
    // One tenth of the annulus unless the material or the design sets the strip (as `rheo simulate`).
    plan = sweep::plan_sweep(design, {a.material_file, M_PI * rig.geometry.mean_diameter_mm / 10, a.threads});
    if (refinement) check_training_material(*refinement, *plan, a);
    if (root && refinement) {
      // --list is a look, not work: it writes nothing.
      const bool write = !a.list && !a.db_path.empty();
      if (write) write_refinement(*refinement);
      std::cerr << fmt::format(
          "rheo sweep: the {} parameter sets where {} is least sure (mean predictive SD of tau/sigma {:.4f} to "
          "{:.4f}){}\n",
          refinement->points, a.refine_file, refinement->least_sd, refinement->most_sd,
          write ? ": design written to " + refinement->path : " (--list: " + refinement->path + " not written)");
    }
    if (root && !a.db_path.empty())
      db.emplace(store::Store::open(a.db_path, {.sync_full = true, .must_exist = a.list}));
  } catch (const std::exception& e) {
    error = e.what();
  }
  // Every rank reads the files; an error on rank 0 is reported by rank 0 alone, one on another
  // rank only (a file missing on that node) by that rank.
  const bool root_ok = ranks.broadcast(error.empty() ? "ok" : "failed") == "ok";
  if (!ranks.all_ok(error.empty())) {
    if (!error.empty() && (root || root_ok))
      std::cerr << (ranks.distributed() ? fmt::format("rheo: error (rank {}): ", ranks.rank()) : "rheo: error: ")
                << error << "\n";
    throw CLI::RuntimeError(1);
  }
  const auto fingerprint = ranks.broadcast(plan_fingerprint(*plan));
  const bool same = fingerprint == plan_fingerprint(*plan);
  if (!ranks.all_ok(same)) {
    if (!same)
      std::cerr << fmt::format(
          "rheo: error (rank {}): this rank planned a different sweep from rank 0's (different "
          "design, material or rheo version on this node?)\n",
          ranks.rank());
    throw CLI::RuntimeError(1);
  }
  if (a.list) {
    if (root) print_plan(*plan, db ? &*db : nullptr);
    return;
  }
  if (!root) {
    ranks.serve(*plan, provenance);
    return;
  }
  sweep::SweepSummary summary;
  try {
    const auto peers = ranks.peers();
    summary = sweep::run_sweep(*plan, *db, provenance, peers.get(), a.quiet ? nullptr : &std::cerr);
  } catch (const std::exception& e) {
    if (!ranks.distributed()) throw;
    std::cerr << "rheo: error: " << e.what() << "\n";
    ranks.abort(1);  // the workers wait for runs that will not come
  }
  std::cout << fmt::format(
      "sweep {}: {} runs: {} stored before, {} stored now, {} failed; {} on {} rank(s); store {}\n", plan->design.name,
      summary.total, summary.already_stored, summary.stored, summary.failed, sweep::duration_text(summary.wall_s),
      ranks.size(), a.db_path);
  if (summary.failed > 0) {
    for (const auto& line : summary.failures) std::cerr << "rheo: failed: " << line << "\n";
    std::cerr << fmt::format("rheo: error: {} of {} runs failed (not stored); running the sweep again retries them\n",
                             summary.failed, summary.total);
    throw CLI::RuntimeError(1);
  }
}

void run_merge_command(const std::vector<std::string>& sources, const std::string& into_path) {
  std::vector<std::filesystem::path> files(sources.begin(), sources.end());
  auto into = store::Store::open(into_path);
  std::size_t copied = 0, duplicates = 0;
  for (const auto& m : sweep::merge_simulations(files, into)) {
    std::cout << fmt::format("{}: {} simulation(s) copied, {} already present\n", m.file, m.copied, m.duplicates);
    copied += m.copied;
    duplicates += m.duplicates;
  }
  std::cout << fmt::format("{}: {} simulation(s) added, {} duplicate(s) left out, {} in all\n", into_path, copied,
                           duplicates, into.counts().simulations);
}

}  // namespace

void add_sweep_commands(CLI::App& rheo) {
  auto args = std::make_shared<SweepArgs>();
  auto* sweep = rheo.add_subcommand(
      "sweep",
      "DEM runs over a design of free parameters (Sobol, Latin hypercube or points) or where an emulator is least "
      "sure (--refine), stored one by one; "
      "resumable; spread over the ranks of mpirun");
  sweep->add_option("--material", args->material_file, "TOML material file (sim/materials/)");
  auto* design = sweep->add_option("--design", args->design_file, "TOML design file (docs/sweep.md)");
  auto* refine = sweep->add_option("--refine", args->refine_file,
                                   "emulator file (rheo emulator build): run the --runs parameter sets where it is "
                                   "least sure (its suggestion is written beside the store as "
                                   "<db>-refine-<runs>-<seed>.toml)");
  design->excludes(refine);
  auto* runs = sweep->add_option("--runs", args->runs, "with --refine: how many parameter sets to add");
  auto* refine_seed = sweep
                          ->add_option("--refine-seed", args->refine_seed,
                                       "with --refine: seed of the candidates (the runs' DEM seed is 1000 + it)")
                          ->capture_default_str();
  refine->needs(runs);
  runs->needs(refine);
  refine_seed->needs(refine);
  sweep->add_option("--db", args->db_path, "store the runs go to (SQLite; created if missing; only rank 0 writes)");
  sweep->add_option("--profile", args->profile, "rig profile (file or id) for the strip length")->capture_default_str();
  sweep->add_option("--threads", args->threads, "OpenMP threads per run (per rank); wins over the design's");
  sweep->add_flag("-q,--quiet", args->quiet, "no progress lines");
  sweep->add_flag("--list", args->list, "print the runs of the design (and, with --db, which are stored) and stop");
  sweep->callback([args] { run_sweep_command(*args); });

  auto* store = rheo.add_subcommand("store", "operations on whole stores");
  store->require_subcommand(1);
  auto sources = std::make_shared<std::vector<std::string>>();
  auto into = std::make_shared<std::string>();
  auto* merge = store->add_subcommand("merge",
                                      "copy the simulations of several stores (a sweep's shards) into one, "
                                      "leaving out runs it already holds");
  merge->add_option("SOURCE", *sources, "stores to copy from")->required()->check(CLI::ExistingFile);
  merge->add_option("--into", *into, "store to copy into (created if missing)")->required();
  merge->callback([sources, into] { run_merge_command(*sources, *into); });
}

}  // namespace rheo::app
