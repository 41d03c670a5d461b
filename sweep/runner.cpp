#include "sweep/runner.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <exception>
#include <mutex>
#include <ostream>
#include <set>
#include <thread>

#include "core/version.hpp"
#include "sim/curve.hpp"

namespace rheo::sweep {

RunResult execute_run(const Plan& plan, const PlannedRun& run, const Provenance& provenance, int rank) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  RunResult r;
  r.index = run.index;
  r.rank = rank;
  r.software_version = software_version();
  try {
    const sim::Curve curve = sim::run_curve(run.config, plan.rates_per_s);
    nlohmann::json j = sim::curve_json(run.config, curve);
    j["software_version"] = software_version();
    j["profile"] = provenance.profile_id;
    j["profile_sha256"] = provenance.profile_sha256;
    r.result_json = j.dump();
    r.ok = true;
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  r.wall_s = std::chrono::duration<double>(clock::now() - start).count();
  return r;
}

store::SimulationRecord simulation_record(const PlannedRun& run, const RunResult& result,
                                          const Provenance& provenance) {
  store::SimulationRecord record;
  record.kind = "dem-shear-cell-2d";
  record.parameters_json = run.parameters.dump();
  record.seed = static_cast<std::int64_t>(run.dem_seed);
  record.result_json = result.result_json;
  record.profile_sha256 = provenance.profile_sha256;
  record.software_version = result.software_version;
  return record;
}

std::vector<std::size_t> runs_to_do(const Plan& plan, const store::Store& db) {
  std::set<std::string> stored;
  for (const auto id : db.list_simulations()) {
    const auto record = db.simulation(id);
    const auto identity = stored_run_identity(record.kind, record.parameters_json, record.result_json);
    if (!identity.empty()) stored.insert(identity);
  }
  std::vector<std::size_t> todo;
  for (const auto& run : plan.runs)
    if (stored.count(run.identity) == 0) todo.push_back(run.index);
  return todo;
}

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {:02} s", s / 60, s % 60);
  return fmt::format("{} h {:02} min", s / 3600, (s % 3600) / 60);
}

namespace {

// The runs still to hand out, shared by the local worker thread and the dispatcher.
class RunQueue {
 public:
  explicit RunQueue(const std::vector<std::size_t>& runs) : runs_(runs.begin(), runs.end()) {}
  std::optional<std::size_t> next() {
    std::lock_guard lock(mutex_);
    if (runs_.empty()) return std::nullopt;
    const auto run = runs_.front();
    runs_.pop_front();
    return run;
  }
  void clear() {
    std::lock_guard lock(mutex_);
    runs_.clear();
  }

 private:
  std::mutex mutex_;
  std::deque<std::size_t> runs_;
};

// Results of the local thread waiting to be stored by the main thread (which owns the store).
class Mailbox {
 public:
  void put(RunResult r) {
    std::lock_guard lock(mutex_);
    results_.push_back(std::move(r));
  }
  std::vector<RunResult> take() {
    std::lock_guard lock(mutex_);
    std::vector<RunResult> out(std::make_move_iterator(results_.begin()), std::make_move_iterator(results_.end()));
    results_.clear();
    return out;
  }

 private:
  std::mutex mutex_;
  std::deque<RunResult> results_;
};

}  // namespace

SweepSummary run_sweep(const Plan& plan, store::Store& db, const Provenance& provenance, Peers* peers,
                       std::ostream* progress) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  SweepSummary summary;
  summary.total = plan.runs.size();
  const auto todo = runs_to_do(plan, db);
  summary.already_stored = summary.total - todo.size();
  const int ranks = 1 + (peers ? peers->count() : 0);
  auto say = [&](const std::string& line) {
    if (progress) *progress << line << "\n" << std::flush;
  };
  const auto& d = plan.design;
  say(
      fmt::format("rheo sweep: {}: {} runs ({} points x {} sigma_n x {} DEM seeds, {} rates each); {} stored "
                  "already, {} to run on {} rank(s)",
                  d.name, summary.total, d.point_count, d.normal_stresses_Pa.size(), d.dem_seeds.size(),
                  plan.rates_per_s.size(), summary.already_stored, todo.size(), ranks));

  RunQueue queue(todo);
  Mailbox mailbox;
  std::thread local([&] {
    while (const auto index = queue.next()) mailbox.put(execute_run(plan, plan.runs[*index], provenance, 0));
  });
  std::size_t finished = 0;
  auto record = [&](const RunResult& r) {
    const auto& run = plan.runs.at(r.index);
    ++finished;
    std::string outcome;
    if (r.ok) {
      const auto id = db.add_simulation(simulation_record(run, r, provenance));
      ++summary.stored;
      outcome = fmt::format("stored as simulation {}", id);
    } else {
      ++summary.failed;
      const auto line = fmt::format("run {} (point {}, sigma_n {} Pa, DEM seed {}) on rank {}: {}", r.index + 1,
                                    run.point + 1, run.normal_stress_Pa, run.dem_seed, r.rank, r.error);
      summary.failures.push_back(line);
      outcome = "FAILED: " + r.error;
    }
    const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
    const double left = elapsed / static_cast<double>(finished) * static_cast<double>(todo.size() - finished);
    say(fmt::format("[{}/{}] point {} sigma_n {} Pa seed {} on rank {}: {} in {}; {} elapsed, about {} left", finished,
                    todo.size(), run.point + 1, run.normal_stress_Pa, run.dem_seed, r.rank, outcome,
                    duration_text(r.wall_s), duration_text(elapsed), duration_text(left)));
  };

  int active_peers = peers ? peers->count() : 0;
  try {
    while (true) {
      bool busy = false;
      for (const auto& r : mailbox.take()) {
        record(r);
        busy = true;
      }
      while (active_peers > 0) {
        auto message = peers->poll();
        if (!message) break;
        busy = true;
        if (message->finished) record(*message->finished);
        const auto next = queue.next();
        peers->assign(message->rank, next);
        if (!next) --active_peers;
      }
      if (finished == todo.size() && active_peers == 0) break;
      if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  } catch (...) {
    // The store refused a record (disk full, damaged file): hand out nothing more, let the run in
    // progress end, and report the error.
    queue.clear();
    if (progress) *progress << "rheo sweep: stopping after the run in progress on this rank\n" << std::flush;
    local.join();
    throw;
  }
  local.join();
  summary.wall_s = std::chrono::duration<double>(clock::now() - start).count();
  return summary;
}

}  // namespace rheo::sweep
