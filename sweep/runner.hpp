#pragma once
// Running a sweep: the runs not yet in the store, one at a time on this process and on every
// other MPI rank (sweep/ranks.hpp), each finished run stored as soon as it arrives, by this
// process alone (rank 0 owns the store: no two processes ever write one SQLite file). Progress
// and an estimate of the time left go to the progress stream.
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "store/store.hpp"
#include "sweep/plan.hpp"

namespace rheo::sweep {

// What is recorded with every result besides the curve: the rig profile that set the strip.
struct Provenance {
  std::string profile_id, profile_sha256;
};

struct RunResult {
  std::size_t index = 0;
  bool ok = false;
  std::string result_json;  // ok: the JSON of `rheo simulate --json`
  std::string error;        // not ok: why
  double wall_s = 0;
  int rank = 0;
  std::string software_version;
};

// One run: the DEM curve at the plan's rates and its JSON, as `rheo simulate --json` writes it
// (sim::curve_json plus software_version, profile, profile_sha256). Errors are returned, not thrown.
RunResult execute_run(const Plan& plan, const PlannedRun& run, const Provenance& provenance, int rank);

// The other ranks as rank 0 sees them. Every message from a worker asks for its next run; the
// ones after the first also carry the run it finished.
class Peers {
 public:
  virtual ~Peers() = default;
  virtual int count() const = 0;
  struct Message {
    int rank = 0;
    std::optional<RunResult> finished;
  };
  virtual std::optional<Message> poll() = 0;  // does not wait
  // The next run for `rank`, or none: it stops.
  virtual void assign(int rank, std::optional<std::size_t> run) = 0;
};

struct SweepSummary {
  std::size_t total = 0, already_stored = 0, stored = 0, failed = 0;
  std::vector<std::string> failures;  // one line per failed run
  double wall_s = 0;
};

// The store record of a finished run: kind "dem-shear-cell-2d", the run's parameters (with its
// "sweep" block), its DEM seed, the result JSON, the profile's hash and the software version.
store::SimulationRecord simulation_record(const PlannedRun& run, const RunResult& result, const Provenance& provenance);

// The indices of the runs of `plan` whose identity is not in `db` yet, in plan order.
std::vector<std::size_t> runs_to_do(const Plan& plan, const store::Store& db);

// Runs every run of `plan` not yet in `db`, on this process (a second thread, so that messages
// are answered while it works) and on `peers` (none: this process alone), storing each result as
// it arrives. `progress` (null: quiet) gets a line per finished run.
SweepSummary run_sweep(const Plan& plan, store::Store& db, const Provenance& provenance, Peers* peers,
                       std::ostream* progress);

// "1 h 05 min", "4 min 10 s", "35 s".
std::string duration_text(double seconds);

}  // namespace rheo::sweep
