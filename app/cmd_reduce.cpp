// `rheo reduce LOG...`: force logs in, the paper's table of τ, σ_n, τ/σ_n and γ̇ out.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/commands.hpp"
#include "app/visit_records.hpp"
#include "core/sha256.hpp"
#include "forcelog/read.hpp"
#include "profile/rig_profile.hpp"
#include "reduction/reduce.hpp"
#include "reduction/stream.hpp"
#include "reduction/visits.hpp"
#include "report/gnuplot.hpp"
#include "report/points.hpp"
#include "report/reduction_figure.hpp"
#include "report/visits.hpp"
#include "store/store.hpp"

namespace rheo::app {
namespace {

struct ReduceArgs {
  std::vector<std::string> logs;
  std::string json_path, csv_path, plot_stem, profile, db_path, visits_path;
  bool skip_unsteady = false;
  bool skip_bad_rows = false;
  bool quiet = false;
};

void create_parent_directories(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
}

// Writes to the named file, or to standard output for "-".
template <typename Writer>
void write_output(const std::string& path, Writer&& write) {
  if (path == "-") {
    write(std::cout);
    std::cout.flush();
    return;
  }
  create_parent_directories(path);
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  write(out);
  if (!out) throw std::runtime_error("error writing " + path);
}

bool ends_with_json(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".json" || ext == ".JSON";
}

std::string file_sha256(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return sha256_hex(s.str());
}

void run_reduce(const ReduceArgs& args) {
  forcelog::ReadOptions read_options;
  read_options.skip_bad_rows = args.skip_bad_rows;
  // With --profile the log's own `rig` need not name a profile on this machine.
  read_options.check_rig = args.profile.empty();
  reduction::ReduceOptions options;
  options.skip_unsteady = args.skip_unsteady;
  const auto warn_skipped = [](const std::string& path, const forcelog::ForceLog& log) {
    if (log.skipped_rows == 0) return;
    std::cerr << fmt::format("rheo: warning: {}: skipped {} bad row(s) on request:\n", path, log.skipped_rows);
    for (const auto& why : log.skipped_reasons) std::cerr << "  " << why << "\n";
  };
  const auto rig_of = [&](const forcelog::ForceLog& header) {
    return profile::resolve_profile(args.profile.empty() ? header.rig : args.profile);
  };
  // The visits need every row after the reduction (visits_of): the logs are read whole. Without
  // them each log is reduced in one pass over its rows, never held in memory (the same numbers,
  // bit for bit: reduction/stream.hpp).
  const bool want_visits = !args.visits_path.empty() || !args.db_path.empty();
  std::vector<forcelog::ForceLog> logs;
  std::vector<profile::RigProfile> rigs;
  std::vector<reduction::LogReduction> reduced;
  for (const auto& path : args.logs) {
    if (want_visits) {
      logs.push_back(forcelog::read_forcelog(path, read_options));
      warn_skipped(path, logs.back());
      rigs.push_back(rig_of(logs.back()));
      reduced.push_back(reduction::reduce_log(logs.back(), rigs.back(), options));
    } else {
      auto streamed = reduction::reduce_forcelog_file(
          path, [&](const forcelog::ForceLog& header) { return rigs.emplace_back(rig_of(header)); }, options,
          read_options);
      warn_skipped(path, streamed.header);
      reduced.push_back(std::move(streamed.reduction));
    }
  }
  const reduction::Reduction result = reduction::compare_logs(std::move(reduced), rigs);
  for (const auto& lr : result.logs)
    for (const auto& w : lr.warnings) std::cerr << "rheo: warning: " << w << "\n";
  // The visits stand on the same reduction (segments, steady windows, tare matches) as the points.
  reduction::VisitTable visits;
  if (want_visits) {
    for (std::size_t i = 0; i < logs.size(); ++i) {
      auto v = reduction::visits_of(logs[i], result.logs[i], rigs[i], i, &visits.warnings);
      visits.visits.insert(visits.visits.end(), v.begin(), v.end());
    }
    for (const auto& w : visits.warnings) std::cerr << "rheo: warning: " << w << "\n";
  }

  const bool stdout_taken = args.json_path == "-" || args.csv_path == "-" || args.visits_path == "-";
  if (!args.quiet) report::write_points_table(result, stdout_taken ? std::cerr : std::cout);
  const nlohmann::ordered_json points = report::points_json(result);
  if (!args.json_path.empty()) write_output(args.json_path, [&](std::ostream& o) { o << points.dump(2) << "\n"; });
  if (!args.csv_path.empty())
    write_output(args.csv_path, [&](std::ostream& o) { report::write_points_csv(result, o); });
  if (!args.visits_path.empty()) {
    if (ends_with_json(args.visits_path))
      write_output(args.visits_path, [&](std::ostream& o) { o << report::visits_json(visits).dump(2) << "\n"; });
    else
      write_output(args.visits_path, [&](std::ostream& o) { report::write_visits_csv(visits, o); });
  }
  if (!args.plot_stem.empty()) {
    const auto files = report::draw_figure(report::reduction_figure(result), args.plot_stem);
    std::cerr << "rheo: figure " << files.png.string() << " and " << files.svg.string() << "\n";
  }
  if (!args.db_path.empty()) {
    create_parent_directories(args.db_path);
    auto db = store::Store::open(args.db_path);
    store::ReductionRecord record;
    for (const auto& path : args.logs) record.inputs.push_back({std::nullopt, path, file_sha256(path)});
    record.parameters_json = report::reduction_parameters_json(result, rigs, options).dump();
    record.points_json = points.dump();
    record.visits = visit_records(visits);
    const auto id = db.add_reduction(record);
    std::cerr << fmt::format("rheo: stored reduction {} ({} visits) in {}\n", id, record.visits.size(), args.db_path);
  }
}

}  // namespace

void add_reduce_command(CLI::App& rheo) {
  static ReduceArgs args;
  auto* cmd =
      rheo.add_subcommand("reduce", "reduce force logs (rheo-forcelog/1) to τ, σ_n, τ/σ_n and γ̇ (paper Eqs. 1-4)");
  cmd->add_option("LOG", args.logs, "force-log files; several (moisture levels) get a one-way ANOVA per speed")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--json", args.json_path, "write the points as a JSON array ('-' = standard output)");
  cmd->add_option("--csv", args.csv_path, "write the points as CSV ('-' = standard output)");
  cmd->add_option(
      "--visits", args.visits_path,
      "write one row per steady window of a work segment (visit): CSV, or JSON when FILE ends in .json ('-' = "
      "standard output, CSV)");
  cmd->add_option("--plot", args.plot_stem, "draw τ, σ_n, τ/σ_n against γ̇ into FILE.png and FILE.svg");
  cmd->add_option("--profile", args.profile, "rig profile (file or id) instead of the logs' `rig`");
  cmd->add_option("--db", args.db_path, "store the reduced points, with their provenance, in this SQLite store");
  cmd->add_flag("--skip-unsteady", args.skip_unsteady,
                "leave out segments that never settle (reported), instead of failing");
  cmd->add_flag("--skip-bad-rows", args.skip_bad_rows,
                "drop malformed data rows (counted and reported), instead of failing");
  cmd->add_flag("-q,--quiet", args.quiet, "do not print the table");
  cmd->callback([] { run_reduce(args); });
}

}  // namespace rheo::app
