// `rheo plan check`, `rheo dryrun` and `rheo acquire`: test plans executed by the run engine, on
// the simulated rig or on the real one, ending in the reduction and a report.
#include <fmt/format.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/commands.hpp"
#include "app/visit_records.hpp"
#include "daq/lenze/safety.hpp"
#include "daq/transport/transport.hpp"
#include "diagnose/diagnosis.hpp"
#include "live/live_feed.hpp"
#include "live/run_feed.hpp"
#include "live/terminal_view.hpp"
#include "live/web_view.hpp"
#include "plant/effect_registry.hpp"
#include "profile/rig_profile.hpp"
#include "reduction/reduce.hpp"
#include "report/gnuplot.hpp"
#include "report/points.hpp"
#include "report/reduction_figure.hpp"
#include "rig/simulated_rig.hpp"
#include "run/auto_operator.hpp"
#include "run/engine.hpp"
#include "run/plan.hpp"
#include "store/forcelog_io.hpp"
#include "store/store.hpp"

namespace rheo::app {
namespace {

// The operator at the rig: the prompt and the live bed height are on the status line (and the
// page); Enter on standard input confirms. Only the live view writes to the terminal.
class TerminalOperator final : public run::Operator {
 public:
  explicit TerminalOperator(live::LiveFeed& feed) : feed_(feed) {}
  bool prompt_done(const run::Step& step, double /*elapsed_s*/, double /*bed_height_mm*/) override {
    if (&step != shown_) {
      shown_ = &step;
      feed_.publish_event("operator", "press Enter when done: " + step.message);
    }
    pollfd in{STDIN_FILENO, POLLIN, 0};
    if (::poll(&in, 1, 0) > 0) {
      std::string line;
      std::getline(std::cin, line);
      return true;
    }
    return false;
  }

 private:
  live::LiveFeed& feed_;
  const run::Step* shown_ = nullptr;
};

// What the operator watches while the plan runs: the status line on standard error (redrawn in
// place on a terminal, a line per step in a log) and, with --live-port, the page on localhost.
class LiveView {
 public:
  LiveView(const profile::RigProfile& rig, const run::Plan& plan, std::optional<std::uint16_t> port)
      : run_feed_(feed_, rig, plan.tare != run::TareMode::none),
        terminal_(feed_, std::cerr, {.ansi = ::isatty(STDERR_FILENO) == 1}) {
    if (port) {
      web_ = std::make_unique<live::WebView>(feed_, *port);
      std::cerr << "rheo: live page on " << web_->url() << "\n";
    }
    terminal_.start();
  }
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;
  // Draws the last status and closes the page before the run's summary is printed.
  void stop() {
    terminal_.stop();
    if (web_) web_->stop();
  }
  ~LiveView() { stop(); }
  live::LiveFeed& feed() { return feed_; }
  run::RunObserver* observer() { return &run_feed_; }

 private:
  live::LiveFeed feed_;
  live::RunFeed run_feed_;
  live::TerminalView terminal_;
  std::unique_ptr<live::WebView> web_;
};

struct RunArgs {
  std::string plan, profile = "opalinski-2016", db = "out/rheo.sqlite", report_dir = "out/report";
  double speedup = 50;
  std::uint64_t seed = 1;
  std::optional<double> moisture_pct;
  double added_load_N = 0;
  std::string simulated;
  std::vector<std::string> effects;  // ID[:name=value,...], each a concealed effect in the simulated rig
  bool list_effects = false;
  std::optional<std::uint16_t> live_port;
};

// The concealed effects as the run's metadata records them: every parameter's value. The
// diagnosis never reads the run's metadata.
nlohmann::json effects_json(const std::vector<plant::EffectSpec>& effects) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : effects) list.push_back({{"id", e.id}, {"parameters", e.values}});
  return list;
}

void check_plan_command(const RunArgs& a) {
  const auto plan = run::load_plan(a.plan);
  const auto rig = profile::resolve_profile(a.profile);
  const auto problems = run::check_plan(plan, rig);
  const auto steps = run::expand_plan(plan);
  std::size_t dwells = 0;
  for (const auto& s : steps) dwells += s.kind == run::StepKind::dwell;
  for (const auto& p : problems) std::cerr << "rheo: " << p << "\n";
  if (!problems.empty())
    throw std::runtime_error(fmt::format("{}: {} problem(s) on rig {}", a.plan, problems.size(), rig.id));
  fmt::print("{}: ok on rig {}: {} steps ({} dwells), {} repetitions, {} speeds\n", a.plan, rig.id, steps.size(),
             dwells, plan.repetitions, plan.speeds_rpm.size());
}

void report_run(store::Store& db, store::RunId run, const profile::RigProfile& rig, const std::string& report_dir) {
  auto log = store::export_forcelog(db, run);
  log.source = fmt::format("{} run {}", db.file().string(), run);
  reduction::ReduceOptions options;
  options.skip_unsteady = true;  // a live run records what it could; the report says what it left out
  const auto result = reduction::reduce_logs({log}, {rig}, options);
  for (const auto& w : result.logs.front().warnings) std::cerr << "rheo: warning: " << w << "\n";
  report::write_points_table(result, std::cout);
  const auto points = report::points_json(result);
  store::ReductionRecord record;
  record.inputs.push_back({run, "", ""});
  record.parameters_json = report::reduction_parameters_json(result, {rig}, options).dump();
  record.points_json = points.dump();
  reduction::VisitTable visits;
  visits.visits = reduction::visits_of(log, result.logs.front(), rig, 0, &visits.warnings);
  for (const auto& w : visits.warnings) std::cerr << "rheo: warning: " << w << "\n";
  record.visits = visit_records(visits);
  const auto reduction_id = db.add_reduction(record);
  std::filesystem::create_directories(report_dir);
  std::ofstream(std::filesystem::path(report_dir) / "points.json") << points.dump(2) << "\n";
  std::ofstream csv(std::filesystem::path(report_dir) / "points.csv");
  report::write_points_csv(result, csv);
  std::ofstream visits_csv(std::filesystem::path(report_dir) / "visits.csv");
  report::write_visits_csv(visits, visits_csv);
  const auto files = report::draw_figure(report::reduction_figure(result), std::filesystem::path(report_dir) / "curve");
  std::cerr << fmt::format(
      "rheo: run {} reduced (reduction {}); report in {}: points.json, points.csv, visits.csv, {}, {}\n", run,
      reduction_id, report_dir, files.png.filename().string(), files.svg.filename().string());
}

int finish(store::Store& db, const run::RunOutcome& outcome, const profile::RigProfile& rig,
           const std::string& report_dir) {
  std::cerr << "\n";
  std::cerr << fmt::format("rheo: run {} {}: {} ({} rows, {} gaps) in {}\n", outcome.run,
                           store::to_string(outcome.status), outcome.reason.empty() ? "plan complete" : outcome.reason,
                           outcome.rows, outcome.gaps, db.file().string());
  if (outcome.rows > 0) {
    try {
      report_run(db, outcome.run, rig, report_dir);
    } catch (const std::exception& e) {
      std::cerr << "rheo: the run could not be reduced: " << e.what() << "\n";
      if (outcome.status == store::ExitStatus::success) throw;
    }
  }
  if (outcome.status != store::ExitStatus::success)
    throw std::runtime_error("run " + std::to_string(outcome.run) + " did not complete: " + outcome.reason);
  return 0;
}

void dryrun_command(const RunArgs& a) {
  if (a.list_effects) {
    std::cout << plant::describe_effects();
    return;
  }
  if (a.plan.empty()) throw std::runtime_error("rheo dryrun: --plan is required (or --list-effects)");
  std::vector<plant::EffectSpec> effects;
  for (const auto& text : a.effects) effects.push_back(plant::parse_effect_spec(text, "--effect"));
  daq::lenze::DriveSafety::install_signal_handlers();
  auto plan = run::load_plan(a.plan);
  const auto rig_profile = profile::resolve_profile(a.profile);
  rig::SimulatedRigOptions sim;
  sim.time_scale = a.speedup;
  sim.seed = a.seed;
  if (a.moisture_pct) plan.moisture_pct = a.moisture_pct;
  if (plan.moisture_pct) sim.powder.moisture_pct = *plan.moisture_pct;
  // The simulated operator sets the plate at the plan's δ, and a dead weight on the plate presses
  // on the normal load cell (Eq. 1: σ = (W + F_n − f_n)/A).
  sim.powder.bed_height_mm = plan.bed_height_mm;
  sim.powder.Fn_at_rest_N += a.added_load_N;
  std::string plant = "mu(I) bed, plant/bed_model.hpp";
  if (!a.simulated.empty()) {
    // The bed follows a simulated curve, so that a dry run with nothing added meets it.
    std::ifstream in(a.simulated);
    if (!in) throw std::runtime_error(a.simulated + ": cannot open the simulated curve");
    const auto curve = diagnose::simulated_curve_from_json(nlohmann::json::parse(in), a.simulated);
    for (const auto& p : curve.points) sim.powder.curve_rate_ratio.emplace_back(p.gamma_dot_per_s, p.ratio);
    // Its packing too, when every point has one: the bed height recorded is then the one the
    // simulation predicts (the diagnosis fits it), not the stated linear dilation.
    if (std::all_of(curve.points.begin(), curve.points.end(), [](const auto& p) { return p.solid_fraction > 0; }))
      for (const auto& p : curve.points)
        sim.powder.curve_rate_solid_fraction.emplace_back(p.gamma_dot_per_s, p.solid_fraction);
    sim.powder.curve_sigma_Pa = curve.sigma_Pa;
    plant = "bed following the simulated curve " + a.simulated;
  }
  sim.effects = effects;
  rig::SimulatedRig rig(rig_profile, sim);
  std::filesystem::path db_path(a.db);
  if (db_path.has_parent_path()) std::filesystem::create_directories(db_path.parent_path());
  auto db = store::Store::open(db_path);
  auto amp_link =
      daq::open_transport(rig.profile().amplifier.link.port, daq::serial_settings(rig.profile().amplifier.link));
  auto drive_link = daq::open_transport(rig.profile().drive.link.port, daq::serial_settings(rig.profile().drive.link));
  run::AutoOperator op(rig);
  run::EngineOptions options;
  options.seed = static_cast<std::int64_t>(a.seed);
  options.device_clock_scale = a.speedup;
  options.metadata_json = nlohmann::json{
      {"dry_run", true},
      {"speedup", a.speedup},
      {"plant", plant},
      {"fill_scatter",
       {{"packing_sd", sim.fill.packing_sd},
        {"friction_per_packing", sim.fill.friction_per_packing},
        {"height_sd_mm", sim.fill.height_sd_mm}}},
      {"moisture_pct", sim.powder.moisture_pct},
      {"added_load_N", a.added_load_N},
      {"concealed_effects",
       effects_json(effects)}}.dump();
  std::cerr << fmt::format("rheo: dry run of {} on simulated {} (SPIDER8 on {}, Lenze on {}), {}x real time\n", a.plan,
                           rig_profile.id, rig.profile().amplifier.link.port, rig.profile().drive.link.port, a.speedup);
  for (const auto& e : effects)
    std::cerr << "rheo: concealed effect " << e.id << " " << nlohmann::json(e.values).dump() << "\n";
  LiveView view(rig.profile(), plan, a.live_port);
  const auto outcome = run::execute_plan(plan, rig.profile(), *amp_link, *drive_link, db, op, view.observer(), options);
  view.stop();
  finish(db, outcome, rig_profile, a.report_dir);
}

void acquire_command(const RunArgs& a) {
  daq::lenze::DriveSafety::install_signal_handlers();
  const auto plan = run::load_plan(a.plan);
  const auto rig = profile::resolve_profile(a.profile);
  std::filesystem::path db_path(a.db);
  if (db_path.has_parent_path()) std::filesystem::create_directories(db_path.parent_path());
  auto db = store::Store::open(db_path);
  auto amp_link = daq::open_transport(rig.amplifier.link.port, daq::serial_settings(rig.amplifier.link));
  auto drive_link = daq::open_transport(rig.drive.link.port, daq::serial_settings(rig.drive.link));
  LiveView view(rig, plan, a.live_port);
  TerminalOperator op(view.feed());
  const auto outcome = run::execute_plan(plan, rig, *amp_link, *drive_link, db, op, view.observer(), {});
  view.stop();
  finish(db, outcome, rig, a.report_dir);
}

}  // namespace

void add_run_commands(CLI::App& rheo) {
  static RunArgs args;
  auto* plan = rheo.add_subcommand("plan", "test plans (TOML)");
  plan->require_subcommand(1);
  auto* check = plan->add_subcommand("check", "check a plan against a rig profile, without hardware");
  check->add_option("PLAN", args.plan, "plan file")->required()->check(CLI::ExistingFile);
  check->add_option("--profile", args.profile, "rig profile (file or id)")->capture_default_str();
  check->callback([] { check_plan_command(args); });

  auto* dry = rheo.add_subcommand("dryrun", "run a plan on the simulated rig (real drivers and engine over ptys)");
  dry->add_option("--plan", args.plan, "plan file (required unless --list-effects)")->check(CLI::ExistingFile);
  dry->add_option("--profile", args.profile, "rig profile (file or id)")->capture_default_str();
  dry->add_option("--speedup", args.speedup, "simulated seconds per wall-clock second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 500.0));
  dry->add_option("--db", args.db, "SQLite run store")->capture_default_str();
  dry->add_option("--report", args.report_dir, "folder for the report (points, figure)")->capture_default_str();
  dry->add_option("--seed", args.seed, "seed of the simulated rig: transducer noise and each fill's bed")
      ->capture_default_str();
  dry->add_option("--moisture-pct", args.moisture_pct, "moisture of the simulated powder (default: the plan's)");
  dry->add_option("--added-load-N", args.added_load_N, "a dead weight on the plate, N (a σ series: one run per load)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 150.0));
  dry->add_option("--simulated", args.simulated,
                  "the simulated bed follows this curve (rheo simulate --json) instead of its own μ(I)");
  dry->add_option("--effect", args.effects,
                  "conceal an effect in the simulated rig: ID[:name=value,...] (repeatable; see --list-effects)");
  dry->add_flag("--list-effects", args.list_effects,
                "list the effects --effect takes, with their parameters and ranges");
  dry->add_option("--live-port", args.live_port, "serve the live page on http://127.0.0.1:PORT/ (0 = any free port)");
  dry->callback([] { dryrun_command(args); });

  auto* acq = rheo.add_subcommand("acquire", "run a plan on the real rig");
  acq->add_option("--plan", args.plan, "plan file")->required()->check(CLI::ExistingFile);
  acq->add_option("--profile", args.profile, "rig profile (file or id)")->required();
  acq->add_option("--db", args.db, "SQLite run store")->capture_default_str();
  acq->add_option("--report", args.report_dir, "folder for the report (points, figure)")->capture_default_str();
  acq->add_option("--live-port", args.live_port, "serve the live page on http://127.0.0.1:PORT/ (0 = any free port)");
  acq->callback([] { acquire_command(args); });
}

}  // namespace rheo::app
