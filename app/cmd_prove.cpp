// `rheo prove make`: concealed-effect cases for a blind test of `rheo diagnose`, each in its own
// folder with its logs and, apart, its truth.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "app/commands.hpp"
#include "diagnose/diagnosis.hpp"
#include "profile/rig_profile.hpp"
#include "prove/case.hpp"
#include "prove/curve.hpp"
#include "prove/score.hpp"
#include "reduction/visits.hpp"
#include "report/gnuplot.hpp"

namespace rheo::app {
namespace {

struct ProveMakeArgs {
  int cases = 20;
  std::uint64_t seed = 1;
  std::string effects;
  std::string out;
  std::string curve = RHEO_BUNDLED_CURVE;
  std::string profile = "opalinski-2016";
};

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

void run_prove_make(const ProveMakeArgs& args) {
  const auto rig = profile::resolve_profile(args.profile);
  const auto curve = prove::read_bed_curve(args.curve);
  const auto specs = prove::draw_cases(args.cases, args.seed, split_list(args.effects));
  const std::filesystem::path out(args.out);
  std::filesystem::create_directories(out);
  nlohmann::json index = {{"format", "rheo-prove-cases/1"},
                          {"seed", args.seed},
                          {"curve", std::filesystem::absolute(args.curve).string()},
                          {"rig", rig.id},
                          {"cases", nlohmann::json::array()}};
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const std::string name = fmt::format("case-{:03d}", k + 1);
    const auto c = prove::make_case(specs[k], curve, rig);
    prove::write_case(c, out / name);
    nlohmann::json logs = nlohmann::json::array();
    for (std::size_t i = 0; i < c.logs.size(); ++i) logs.push_back(name + "/log" + std::to_string(i + 1) + ".csv");
    // The index names what a diagnosis reads; each truth stays in its folder's truth.json.
    index["cases"].push_back({{"id", name}, {"logs", logs}, {"truth", name + "/truth.json"}});
    std::cerr << fmt::format("rheo prove: {} ({} log{})\n", name, c.logs.size(), c.logs.size() == 1 ? "" : "s");
  }
  std::ofstream(out / "cases.json") << index.dump(2) << "\n";
  std::cout << fmt::format("rheo prove: {} cases in {} (index cases.json)\n", specs.size(), out.string());
}

struct ProveRunArgs {
  int cases = 60;
  std::uint64_t seed = 1;
  std::string effects;
  std::string json_path;
  std::string report_dir;
  std::string curve = RHEO_BUNDLED_CURVE;
  std::string profile = "opalinski-2016";
  int threads = 0;
};

// The diagnosis of one case, blind: it sees the case's logs and the simulated curve, never its
// truth. The generator (prove/) and the diagnosis (diagnose/) meet only here, in the app.
nlohmann::json diagnose_blind(const prove::Case& c, const diagnose::SimulatedCurve& curve,
                              const profile::RigProfile& rig) {
  try {
    std::vector<profile::RigProfile> rigs(c.logs.size(), rig);
    reduction::ReduceOptions options;
    options.skip_unsteady = true;
    diagnose::DiagnosisInput in;
    in.visits = reduction::reduce_visits(c.logs, rigs, options);
    in.rigs = rigs;
    in.curves = {curve};
    for (const auto& log : c.logs) {
      in.log_sources.push_back(log.source);
      if (const auto* after = log.find_metadata("moisture_after_pct"))
        in.log_metadata_moisture_after[log.source] = *after;
    }
    return diagnose::to_json(diagnose::diagnose(in));
  } catch (const std::exception& e) {
    return {{"verdict", "error"},
            {"effects", nlohmann::json::array()},
            {"parameters", nlohmann::json::object()},
            {"error", e.what()}};
  }
}

void print_proof(const nlohmann::json& s, std::ostream& out) {
  out << fmt::format("cases {}  right {:.1f} %  acceptable {:.1f} %  null cases {}  answered none {:.1f} %\n",
                     s["cases"].size(), 100 * s["accuracy"].get<double>(), 100 * s.value("acceptable_rate", 0.0),
                     s["null_cases"].get<int>(),
                     s["null_none_rate"].is_number() ? 100 * s["null_none_rate"].get<double>() : 0.0);
  // Per effect: cases, found (right), misnamed (another effect named), missed (none), cannot tell.
  std::map<std::string, std::array<int, 6>> rows;
  for (const auto& c : s["cases"]) {
    auto& r = rows[c["effect"].get<std::string>()];
    r[0]++;
    if (!c.value("detectable", true)) r[5]++;
    const std::string named = c["named"].get<std::string>();
    if (c["right"].get<bool>())
      r[1]++;
    else if (named == "none")
      r[3]++;
    else if (named == "unidentifiable")
      r[4]++;
    else
      r[2]++;
  }
  // "below limit": cases whose effect stays under the detection limit even at the top of its
  // range on their design (λ < 25, prove/case.cpp); `none` is right for them.
  out << fmt::format("{:<24} {:>6} {:>6} {:>9} {:>7} {:>12} {:>12}\n", "true effect", "cases", "right", "misnamed",
                     "missed", "cannot tell", "below limit");
  for (const auto& [id, r] : rows)
    out << fmt::format("{:<24} {:>6} {:>6} {:>9} {:>7} {:>12} {:>12}\n", id, r[0], r[1], r[2], r[3], r[4], r[5]);
}

void run_prove(const ProveRunArgs& args) {
  const auto rig = profile::resolve_profile(args.profile);
  const auto bed = prove::read_bed_curve(args.curve);
  std::ifstream curve_in(args.curve);
  const auto curve = diagnose::simulated_curve_from_json(nlohmann::json::parse(curve_in), args.curve);
  const auto specs = prove::draw_cases(args.cases, args.seed, split_list(args.effects));
  std::vector<prove::Case> cases(specs.size());
  std::vector<nlohmann::json> diagnoses(specs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex say;
  const unsigned threads =
      args.threads > 0 ? static_cast<unsigned>(args.threads) : std::max(1u, std::thread::hardware_concurrency());
  const bool terminal = isatty(STDERR_FILENO) != 0;
  auto worker = [&] {
    for (std::size_t k = next++; k < specs.size(); k = next++) {
      try {
        cases[k] = prove::make_case(specs[k], bed, rig);
        diagnoses[k] = diagnose_blind(cases[k], curve, rig);
      } catch (const std::exception& e) {
        // A case the generator could not make is scored as a failure, not dropped.
        cases[k].spec = specs[k];
        cases[k].truth.effect = specs[k].effect;
        cases[k].truth.size = specs[k].size;
        diagnoses[k] = {{"verdict", "error"},
                        {"effects", nlohmann::json::array()},
                        {"parameters", nlohmann::json::object()},
                        {"error", std::string("make_case: ") + e.what()}};
      }
      std::lock_guard lock(say);
      ++done;
      if (terminal)
        std::cerr << fmt::format("\rrheo prove: {}/{} cases diagnosed", done.load(), specs.size()) << std::flush;
      else if (done % 10 == 0 || done == specs.size())
        std::cerr << fmt::format("rheo prove: {}/{} cases diagnosed\n", done.load(), specs.size());
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (terminal) std::cerr << "\n";
  nlohmann::json summary = prove::score(
      [&] {
        std::vector<prove::Truth> truths;
        for (const auto& c : cases) truths.push_back(c.truth);
        return truths;
      }(),
      diagnoses);
  summary["seed"] = args.seed;
  summary["curve"] = args.curve;
  print_proof(summary, std::cout);
  if (!args.json_path.empty()) {
    if (args.json_path == "-")
      std::cout << summary.dump(2) << "\n";
    else
      std::ofstream(args.json_path) << summary.dump(2) << "\n";
  }
  if (!args.report_dir.empty()) {
    const std::filesystem::path dir(args.report_dir);
    std::filesystem::create_directories(dir);
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const auto folder = dir / fmt::format("case-{:03d}", k + 1);
      prove::write_case(cases[k], folder);
      std::ofstream(folder / "diagnosis.json") << diagnoses[k].dump(2) << "\n";
    }
    std::ofstream(dir / "proof.json") << summary.dump(2) << "\n";
    // Detection rate against the effect's size, by size tercile of its range: the detection limit.
    report::Figure f;
    f.title = "Detection rate against effect size (rheo prove)";
    report::Panel p{
        "detection", "size tercile of the effect's range (1 small .. 3 large)", "named right (fraction)", false, {}};
    for (const auto& [id, e] : summary["per_effect"].items()) {
      if (!e.contains("by_size")) continue;
      report::Series series{id, {}, {}, {}, "linespoints"};
      int k = 0;
      for (const auto& t : e["by_size"]) {
        ++k;
        if (!t["detection_rate"].is_number()) continue;
        series.x.push_back(k);
        series.y.push_back(t["detection_rate"].get<double>());
      }
      if (!series.x.empty()) p.series.push_back(series);
    }
    f.panels = {p};
    f.panel_width_px = 900;
    try {
      report::draw_figure(f, dir / "detection");
    } catch (const std::exception& e) {
      std::cerr << "rheo: warning: no figure: " << e.what() << "\n";
    }
    std::cerr << fmt::format("rheo prove: every case's logs, truth and diagnosis in {}\n", dir.string());
  }
}

}  // namespace

void add_prove_commands(CLI::App& rheo) {
  auto* prove = rheo.add_subcommand("prove", "blind test of the diagnosis on concealed-effect cases");
  // `rheo prove` alone runs the proof; `rheo prove make` only writes the cases.
  prove->require_subcommand(0, 1);
  static ProveRunArgs run;
  prove->add_option("--cases", run.cases, "number of cases (at least 20 % are null cases)")->check(CLI::PositiveNumber);
  prove->add_option("--seed", run.seed, "seed of the whole set");
  prove->add_option("--effects", run.effects, "comma-separated effect ids to draw from (default: all 17)");
  prove->add_option("--json", run.json_path, "the score as JSON ('-' = standard output)");
  prove->add_option("--report", run.report_dir, "folder for every case's logs, truth and diagnosis, and the figures");
  prove->add_option("--curve", run.curve, "simulated curve the beds follow and the diagnosis compares with")
      ->capture_default_str();
  prove->add_option("--profile", run.profile, "rig profile (file or id)")->capture_default_str();
  prove->add_option("--threads", run.threads, "cases diagnosed at once (default: one per core)");
  prove->callback([prove] {
    if (prove->get_subcommands().empty()) run_prove(run);
  });
  static ProveMakeArgs args;
  auto* make = prove->add_subcommand(
      "make", "write N concealed-effect cases (logs, case.json; truth.json apart) and cases.json");
  make->add_option("--cases", args.cases, "number of cases (at least 20 % are null cases)")
      ->check(CLI::NonNegativeNumber);
  make->add_option("--seed", args.seed, "seed of the whole set (each case records its own)");
  make->add_option("--effects", args.effects, "comma-separated effect ids to draw from (default: all 17)");
  make->add_option("--out", args.out, "folder for the case folders and cases.json")->required();
  make->add_option("--curve", args.curve, "simulated curve (rheo simulate --json) the beds follow")
      ->capture_default_str();
  make->add_option("--profile", args.profile, "rig profile (file or id)")->capture_default_str();
  make->callback([] { run_prove_make(args); });
}

}  // namespace rheo::app
