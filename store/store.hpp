#pragma once
// The run store: one SQLite file (WAL mode, foreign keys on) holding runs in the shape of
// bluesky's event model — start record, stream descriptors, append-only raw sample blocks,
// events, stop record — and everything derived from runs, each with its provenance.
// The record shapes are in store/records.hpp; each table's columns, defined once, in
// store/columns.hpp (from which store/schema.cpp builds the tables).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "store/records.hpp"

namespace rheo::store {

// A store that cannot be opened, is damaged, or refuses a record; the message names the file.
class StoreError : public std::runtime_error {
 public:
  StoreError(const std::string& file, const std::string& problem);
};

// The disk is full, or the store reached OpenOptions::max_size_bytes (SQLITE_FULL): nothing was
// written by the refused statement; everything committed before it is intact.
class StoreFullError : public StoreError {
 public:
  using StoreError::StoreError;
};

struct OpenOptions {
  // FULL: a committed transaction survives kill -9 and power loss. NORMAL (WAL) survives kill -9
  // of the process but may lose the last commits on power loss; it is faster per commit.
  bool sync_full = true;
  // Refuse to create a file that does not exist (e.g. `rheo runs` on a mistyped path).
  bool must_exist = false;
  // Open an existing store for reading only (SQLITE_OPEN_READONLY; implies must_exist): the file
  // is left byte for byte, its journal mode is not switched to WAL, and a store in rollback-journal
  // mode gets no -wal or -shm file beside it, so a store committed to a repository can be read
  // from a read-only checkout without showing up as changed. A store of an older schema is
  // refused (it cannot be migrated without writing). Every write fails with a StoreError.
  bool read_only = false;
  // A quota: the store refuses to grow beyond about this size, exactly as on a full disk
  // (StoreFullError). Tests use it to fill the "disk" without filling the machine's.
  // (The {} lets designated initialisers leave it out without -Wmissing-field-initializers.)
  std::optional<std::uint64_t> max_size_bytes{};
};

class Store {
 public:
  struct Impl;  // the SQLite connection and prepared statements (store.cpp)

  // Opens (creating it if allowed) and migrates to current_schema_version. A file written by a
  // newer version of rheo is refused, not downgraded.
  static Store open(const std::filesystem::path& file, const OpenOptions& options = {});
  ~Store();
  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;

  const std::filesystem::path& file() const;
  int schema_version() const;

  // A transaction the caller controls: nothing is visible to other readers, or durable, before
  // commit(); destroying an uncommitted one rolls back. The run engine commits once per block (or
  // once per second); an import commits once. Without one, each call below commits on its own.
  class Transaction {
   public:
    explicit Transaction(Store& store);
    ~Transaction();
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    void commit();

   private:
    Impl* impl_;  // the store's state, which stays put when the Store object is moved
    bool open_ = true;
  };

  // Run model. Raw records are immutable: the database refuses UPDATE and DELETE on them.
  RunId begin_run(const RunStart& start);  // fills software_version, started_at, sha256 if empty
  StreamId add_stream(RunId run, const StreamDescriptor& stream);
  // Appends rows [first_sample, first_sample + n) of one stream. first_sample must continue the
  // stream exactly (0 for the first block); the stream's type must match the overload.
  BlockId append_block(StreamId stream, std::int64_t first_sample, std::span<const double> samples);
  BlockId append_block(StreamId stream, std::int64_t first_sample, std::span<const std::int32_t> samples);
  BlockId append_block(StreamId stream, std::int64_t first_sample, std::span<const std::string> samples);
  EventId add_event(RunId run, const RunEvent& event);
  void end_run(RunId run, const RunStop& stop);  // fills stopped_at if empty
  // Runs that have no stop record (the process died mid-run) get one with exit status `aborted`.
  // The run engine calls this when it opens the store; returns the runs it closed.
  std::vector<RunId> mark_unfinished_runs_aborted(std::string_view reason = "no stop record when the store was opened");

  // Reading back.
  std::vector<RunSummary> list_runs() const;
  RunStart run_start(RunId run) const;
  std::optional<RunStop> run_stop(RunId run) const;
  std::vector<Stream> streams(RunId run) const;   // in the order they were added
  std::vector<RunEvent> events(RunId run) const;  // by sample index, then insertion order
  std::vector<BlockInfo> blocks(StreamId stream) const;
  std::vector<double> read_f64(StreamId stream) const;  // all blocks concatenated
  std::vector<std::int32_t> read_i32(StreamId stream) const;
  std::vector<std::string> read_text(StreamId stream) const;

  // Derived records, each with its provenance.
  ReductionId add_reduction(const ReductionRecord& reduction);
  SimulationId add_simulation(const SimulationRecord& simulation);
  FitId add_fit(const FitRecord& fit);
  DiagnosisId add_diagnosis(const DiagnosisRecord& diagnosis);
  ReductionRecord reduction(ReductionId id) const;
  SimulationRecord simulation(SimulationId id) const;
  FitRecord fit(FitId id) const;
  DiagnosisRecord diagnosis(DiagnosisId id) const;
  std::vector<ReductionId> reductions_of_run(RunId run) const;
  std::vector<SimulationId> list_simulations() const;
  // How many records of each kind the store holds (e.g. to refuse merging what cannot be merged).
  struct Counts {
    std::int64_t runs = 0, reductions = 0, simulations = 0, fits = 0, diagnoses = 0;
  };
  Counts counts() const;

 private:
  explicit Store(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// "2026-12-13T01:33:15.123Z": the time stamps the store writes.
std::string utc_now_iso8601();

}  // namespace rheo::store
