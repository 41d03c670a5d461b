// `rheo emulator build --db F --out E.json`: Gaussian-process emulators of the DEM's τ/σ and φ
// trained on a store's runs; `rheo emulator check E.json [--db F]`: their leave-one-out and
// held-out errors against the DEM's seed-to-seed SD; `rheo emulator suggest E.json --runs K --out
// more.toml`: the K parameter sets where the emulator is least sure, as a sweep design.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "app/commands.hpp"
#include "app/emulator_file.hpp"
#include "core/sha256.hpp"
#include "core/version.hpp"
#include "emulator/suggest.hpp"
#include "emulator/training.hpp"

namespace rheo::app {
namespace {

struct BuildArgs {
  std::string db, out, design_file, design_name, seed_sd_db;
  std::size_t max_points = 800;
  std::uint64_t seed = 1;
  int starts = 6;
  bool quiet = false;
};

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the file", path));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void run_build(const BuildArgs& a) {
  auto t = emulator::read_training(a.db);
  if (t.free.empty())
    throw std::runtime_error(
        fmt::format("{}: no parameter varies over its {} DEM runs (mu, mu-rol, damping, "
                    "normal-stress-Pa): nothing to emulate",
                    a.db, t.runs));
  // A deterministic thinning when the store holds more points than one process can be fitted on
  // in seconds (the fit is O(n³)).
  std::vector<emulator::TrainingPoint> points = t.points;
  std::size_t thinned = 0;
  if (points.size() > a.max_points) {
    std::mt19937_64 rng(a.seed);
    std::shuffle(points.begin(), points.end(), rng);
    thinned = points.size() - a.max_points;
    points.resize(a.max_points);
  }
  if (!a.quiet)
    std::cerr << fmt::format(
        "rheo emulator build: {} DEM runs, {} points ({} without a finite SE skipped{}), free: {}\n", t.runs,
        points.size(), t.points_skipped, thinned ? fmt::format(", {} thinned out", thinned) : "",
        fmt::join(t.free, ", "));
  emulator::FitOptions options;
  options.seed = a.seed;
  options.starts = a.starts;
  auto e = emulator::Emulator::train(points, t.free, t.fixed, options);
  e.particle_d_mm = t.particle_d_mm;
  e.particle_density_kg_m3 = t.particle_density_kg_m3;
  if (t.normal_stresses_Pa.size() == 1) e.normal_stress_Pa = t.normal_stresses_Pa.front();
  const std::string bytes = file_bytes(a.db);
  nlohmann::json prov;
  prov["db"] = a.db;
  prov["db_sha256"] = sha256_hex(bytes);
  prov["rows"] = t.runs;
  prov["points"] = points.size();
  prov["points_thinned"] = thinned;
  prov["points_skipped"] = t.points_skipped;
  prov["software_version"] = software_version();            // the build that trained the emulator
  prov["dem_software_versions"] = t.dem_software_versions;  // ... and those that ran the DEM
  prov["design"] = a.design_name.empty() ? t.design : a.design_name;
  if (!a.design_file.empty()) {
    prov["design_file"] = a.design_file;
    prov["design_file_sha256"] = sha256_hex(file_bytes(a.design_file));
  }
  prov["command"] =
      fmt::format("rheo emulator build --db {} --out {} --max-points {} --seed {} --starts {}{}", a.db, a.out,
                  a.max_points, a.seed, a.starts, a.seed_sd_db.empty() ? "" : " --seed-sd-db " + a.seed_sd_db);
  prov["seed_to_seed_sd"] = t.seed_sd;
  prov["seed_to_seed_groups"] = t.seed_sd_groups;
  if (!a.seed_sd_db.empty()) {
    // A training design of one seed per point leaves the seed-to-seed SD to another store's
    // repeated seeds (the held-out check runs): it is taken from there, and the store named.
    if (!t.seed_sd.empty())
      throw std::runtime_error(
          fmt::format("rheo emulator build: --seed-sd-db: {} has repeated seeds of its own ({} "
                      "parameter sets); leave --seed-sd-db out",
                      a.db, t.seed_sd_groups));
    const auto other = emulator::read_training(a.seed_sd_db);
    if (other.seed_sd.empty())
      throw std::runtime_error(fmt::format(
          "rheo emulator build: --seed-sd-db: {} has no parameter set run with two or more DEM seeds", a.seed_sd_db));
    prov["seed_to_seed_sd"] = other.seed_sd;
    prov["seed_to_seed_groups"] = other.seed_sd_groups;
    prov["seed_to_seed_db"] = a.seed_sd_db;
    prov["seed_to_seed_db_sha256"] = sha256_hex(file_bytes(a.seed_sd_db));
  }
  prov["rates_per_s"] = t.rates_per_s;
  prov["normal_stresses_Pa"] = t.normal_stresses_Pa;
  prov["dem"] = t.dem;
  e.provenance = prov;
  write_emulator(a.out, e);
  if (!a.quiet) {
    for (const auto* which : {"ratio", "solid_fraction"}) {
      const auto& gp = std::string(which) == "ratio" ? e.ratio_process() : e.solid_fraction_process();
      std::string scales;
      for (std::size_t k = 0; k < e.inputs().size(); ++k)
        scales += fmt::format(" {}={:.3g}", e.inputs()[k].name, gp.hyperparameters().length_scales[k]);
      std::cerr << fmt::format("  {:<15} signal SD {:.4g}, nugget SD {:.4g}, length scales (of the range):{}\n", which,
                               std::sqrt(gp.hyperparameters().signal_variance) * gp.y_scale(), gp.nugget_sd(), scales);
    }
    std::cerr << "wrote " << a.out << "\n";
  }
}

// Errors of one output: leave-one-out (closed form) and, when given, held-out DEM points.
struct ErrorSummary {
  double rmse = 0, coverage95 = 0, mean_sd = 0;
  std::size_t n = 0;
};

nlohmann::json summary_json(const ErrorSummary& s) {
  return {{"rmse", s.rmse}, {"coverage95", s.coverage95}, {"mean_predictive_sd", s.mean_sd}, {"points", s.n}};
}

void run_check(const std::string& path, const std::string& db, const std::string& json_out) {
  const auto e = read_emulator(path);
  const auto& prov = e.provenance;
  const auto seed_sd = prov.value("seed_to_seed_sd", nlohmann::json::object());
  nlohmann::json report;
  report["emulator"] = path;
  // The held-out store's own repeated seeds give a seed-to-seed SD too; where the training store
  // had no repeats it is the only one, and the errors are judged against it.
  std::optional<emulator::TrainingSet> held_out;
  if (!db.empty()) held_out = emulator::read_training(db);
  auto reference_sd = [&](const std::string& output) {
    const double own = seed_sd.value(output, 0.0);
    if (own > 0 || !held_out) return own;
    const auto it = held_out->seed_sd.find(output);
    return it == held_out->seed_sd.end() ? 0.0 : it->second;
  };
  std::cout << fmt::format("emulator {}: {} training points from {} DEM runs ({}), free: {}\n", path,
                           e.training().size(), prov.value("rows", 0), prov.value("software_version", "?"),
                           fmt::join(e.free_parameters(), ", "));
  if (held_out && !held_out->seed_sd.empty())
    std::cout << fmt::format(
        "seed-to-seed SD of {} ({} parameter sets with repeated seeds, {} dof): tau/sigma {:.4f}, phi {:.4f}{}\n", db,
        held_out->seed_sd_groups, held_out->seed_sd.at("dof"), held_out->seed_sd.at("ratio"),
        held_out->seed_sd.at("solid_fraction"),
        seed_sd.value("ratio", 0.0) > 0 ? ""
                                        : " (the training store has no repeats: the errors are judged against this)");
  std::cout << fmt::format("{:<15} {:>9} {:>10} {:>10} {:>10} {:>10} {:>8}\n", "output", "test", "points", "RMSE",
                           "seed SD", "RMSE/SD", "cover95");
  auto print = [&](const char* output, const char* test, const ErrorSummary& s, double sd) {
    std::cout << fmt::format("{:<15} {:>9} {:>10} {:>10.4f} {:>10} {:>10} {:>7.1f}%\n", output, test, s.n, s.rmse,
                             sd > 0 ? fmt::format("{:.4f}", sd) : "unknown",
                             sd > 0 ? fmt::format("{:.2f}", s.rmse / sd) : "-", 100 * s.coverage95);
  };
  for (const std::string output : {"ratio", "solid_fraction"}) {
    const auto& gp = output == "ratio" ? e.ratio_process() : e.solid_fraction_process();
    ErrorSummary loo;
    double ss = 0, sd_sum = 0;
    std::size_t inside = 0;
    for (std::size_t i = 0; i < gp.size(); ++i) {
      const auto p = gp.leave_one_out(i);
      const double r = gp.y()[static_cast<Eigen::Index>(i)] - p.mean;
      ss += r * r;
      sd_sum += p.sd;
      if (std::abs(r) <= 1.96 * p.sd) ++inside;
    }
    loo.n = gp.size();
    loo.rmse = std::sqrt(ss / static_cast<double>(loo.n));
    loo.coverage95 = static_cast<double>(inside) / static_cast<double>(loo.n);
    loo.mean_sd = sd_sum / static_cast<double>(loo.n);
    const double sd = reference_sd(output);
    print(output.c_str(), "LOO", loo, sd);
    report[output]["leave_one_out"] = summary_json(loo);
    report[output]["seed_to_seed_sd"] = sd;
    if (held_out) {
      // Held out: the DEM points of the store that are not training points of this emulator.
      const auto& t = *held_out;
      std::set<std::pair<std::int64_t, std::uint64_t>> trained;
      const bool same_store = prov.value("db_sha256", "") == sha256_hex(file_bytes(db));
      if (same_store)
        for (const auto& p : e.training()) trained.insert({p.run, p.seed});
      ErrorSummary held;
      double hs = 0, hsd = 0;
      std::size_t hin = 0, lacking_input = 0;
      for (const auto& p : t.points) {
        if (trained.count({p.run, p.seed})) continue;
        // An input is the point's own (a parameter that varies over the held-out store), else the
        // held-out store's one value of it, else the emulator's fixed value.
        std::vector<double> raw;
        bool known = true;
        for (const auto& in : e.inputs()) {
          if (const auto it = p.inputs.find(in.name); it != p.inputs.end())
            raw.push_back(it->second);
          else if (const auto f = t.fixed.find(in.name); f != t.fixed.end())
            raw.push_back(f->second);
          else if (const auto g = e.fixed_parameters().find(in.name); g != e.fixed_parameters().end())
            raw.push_back(g->second);
          else
            known = false;
        }
        if (!known) {
          ++lacking_input;
          continue;
        }
        const auto pred = output == "ratio" ? e.predict_ratio(raw.data()) : e.predict_solid_fraction(raw.data());
        const double y = output == "ratio" ? p.ratio : p.solid_fraction;
        const double se = output == "ratio" ? p.ratio_se : p.solid_fraction_se;
        const double total = std::sqrt(pred.sd * pred.sd + se * se + gp.nugget_sd() * gp.nugget_sd());
        hs += (y - pred.mean) * (y - pred.mean);
        hsd += pred.sd;
        if (std::abs(y - pred.mean) <= 1.96 * total) ++hin;
        ++held.n;
      }
      if (held.n > 0) {
        held.rmse = std::sqrt(hs / static_cast<double>(held.n));
        held.coverage95 = static_cast<double>(hin) / static_cast<double>(held.n);
        held.mean_sd = hsd / static_cast<double>(held.n);
        print(output.c_str(), "held-out", held, sd);
        report[output]["held_out"] = summary_json(held);
      } else {
        std::cout << fmt::format("{:<15} {:>9} no point of {} {}\n", output, "held-out", db,
                                 lacking_input > 0 ? "has all the emulator's inputs" : "is outside the training set");
      }
    }
  }
  if (held_out && !held_out->seed_sd.empty()) report["held_out_store_seed_to_seed_sd"] = held_out->seed_sd;
  std::cout << "(RMSE of single DEM points, which scatter by the seed-to-seed SD themselves; cover95: the share "
               "inside the 95 % band of the emulator's SD, the point's SE and the nugget)\n";
  if (!json_out.empty()) {
    std::ofstream out(json_out);
    out << report.dump(2) << "\n";
  }
}

struct SuggestArgs {
  std::string emulator, out;
  emulator::SuggestOptions options;
};

void run_suggest(const SuggestArgs& a) {
  const auto e = read_emulator(a.emulator);
  if (a.options.runs < 1) throw std::runtime_error("rheo emulator suggest: --runs: expected at least 1");
  const auto chosen = emulator::suggest_points(e, a.options);
  const auto toml = emulator::suggested_design_toml(e, a.emulator, a.options, chosen);
  std::ofstream out(a.out);
  if (!out) throw std::runtime_error("cannot write " + a.out);
  out << toml;
  std::cerr << fmt::format("rheo emulator suggest: {} points in {} (predictive SD {:.4f} to {:.4f})\n", chosen.size(),
                           a.out, chosen.empty() ? 0.0 : chosen.back().ratio_sd,
                           chosen.empty() ? 0.0 : chosen.front().ratio_sd);
}

}  // namespace

void add_emulator_commands(CLI::App& rheo) {
  auto* cmd = rheo.add_subcommand("emulator", "Gaussian-process emulators of the DEM: build, check, suggest runs");
  cmd->require_subcommand(1);
  auto build = std::make_shared<BuildArgs>();
  auto* b = cmd->add_subcommand("build", "train the emulator of tau/sigma and phi on a store's DEM runs");
  b->add_option("--db", build->db, "store with DEM runs (rheo simulate --db, rheo sweep)")->required();
  b->add_option("--out", build->out, "emulator file to write (JSON)")->required();
  b->add_option("--design-file", build->design_file, "the sweep design the runs came from (recorded with its sha256)");
  b->add_option("--design-name", build->design_name, "name of the design (default: the runs' sweep name)");
  b->add_option("--max-points", build->max_points, "train on at most this many points (a seeded thinning)")
      ->capture_default_str();
  b->add_option("--seed", build->seed, "seed of the hyperparameter starts and the thinning")->capture_default_str();
  b->add_option("--starts", build->starts, "starts of the marginal-likelihood maximisation")->capture_default_str();
  b->add_option("--seed-sd-db", build->seed_sd_db,
                "store whose repeated DEM seeds give the seed-to-seed SD, when the training store has none (the "
                "held-out check runs)");
  b->add_flag("-q,--quiet", build->quiet, "no progress lines");
  b->callback([build] { run_build(*build); });

  auto path = std::make_shared<std::string>();
  auto db = std::make_shared<std::string>();
  auto json = std::make_shared<std::string>();
  auto* c = cmd->add_subcommand("check", "leave-one-out and held-out errors against the DEM's seed-to-seed SD");
  c->add_option("EMULATOR", *path, "emulator file (rheo emulator build)")->required();
  c->add_option("--db", *db, "store of DEM runs: its points outside the training set are held out");
  c->add_option("--json", *json, "write the errors as JSON");
  c->callback([path, db, json] { run_check(*path, *db, *json); });

  auto suggest = std::make_shared<SuggestArgs>();
  auto* s = cmd->add_subcommand("suggest", "the runs where the emulator is least sure, as a sweep design (points)");
  s->add_option("EMULATOR", suggest->emulator, "emulator file")->required();
  s->add_option("--runs", suggest->options.runs, "how many parameter sets")->capture_default_str();
  s->add_option("--out", suggest->out, "design file to write (TOML, design = \"points\")")->required();
  s->add_option("--name", suggest->options.name, "the design's name");
  s->add_option("--seed", suggest->options.seed, "seed of the candidates")->capture_default_str();
  s->add_option("--dem-seeds", suggest->options.dem_seeds, "DEM seeds of the new runs (default: 1000 + seed)")
      ->delimiter(',');
  s->callback([suggest] { run_suggest(*suggest); });
}

}  // namespace rheo::app
