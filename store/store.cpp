#include "store/store.hpp"

#include <SQLiteCpp/SQLiteCpp.h>
#include <SQLiteCpp/Savepoint.h>
#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstring>
#include <ctime>
#include <map>
#include <nlohmann/json.hpp>

#include "core/sha256.hpp"
#include "core/version.hpp"
#include "store/schema.hpp"

namespace rheo::store {

StoreError::StoreError(const std::string& file, const std::string& problem)
    : std::runtime_error(file + ": " + problem) {}

std::string_view to_string(SampleType type) {
  switch (type) {
    case SampleType::f64:
      return "f64";
    case SampleType::i32:
      return "i32";
    case SampleType::text:
      return "text";
  }
  return "?";
}

std::optional<SampleType> sample_type_from_string(std::string_view name) {
  if (name == "f64") {
    return SampleType::f64;
  }
  if (name == "i32") {
    return SampleType::i32;
  }
  if (name == "text") {
    return SampleType::text;
  }
  return std::nullopt;
}

std::string_view to_string(ExitStatus status) {
  switch (status) {
    case ExitStatus::success:
      return "success";
    case ExitStatus::failed:
      return "failed";
    case ExitStatus::aborted:
      return "aborted";
  }
  return "?";
}

std::optional<ExitStatus> exit_status_from_string(std::string_view name) {
  if (name == "success") {
    return ExitStatus::success;
  }
  if (name == "failed") {
    return ExitStatus::failed;
  }
  if (name == "aborted") {
    return ExitStatus::aborted;
  }
  return std::nullopt;
}

std::string utc_now_iso8601() {
  using namespace std::chrono;
  const auto now = system_clock::now();
  const std::time_t seconds = system_clock::to_time_t(now);
  const auto millis = duration_cast<milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  char out[40];
  std::snprintf(out, sizeof out, "%s.%03dZ", text, static_cast<int>(millis));
  return out;
}

namespace detail {

// Payload packing of store/records.hpp (SampleType): little endian whatever the host.
template <typename T>
void append_le(std::string& payload, T value) {
  using U = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint32_t>;
  auto bits = std::bit_cast<U>(value);
  char bytes[sizeof(U)];
  for (std::size_t i = 0; i < sizeof(U); ++i) {
    bytes[i] = static_cast<char>((bits >> (8 * i)) & 0xffu);
  }
  payload.append(bytes, sizeof(U));
}

// Whole spans at once: on a little-endian host the payload is the array's own bytes.
template <typename T>
void append_all_le(std::string& payload, std::span<const T> values) {
  if constexpr (std::endian::native == std::endian::little) {
    payload.append(reinterpret_cast<const char*>(values.data()), values.size_bytes());
  } else {
    for (T v : values) {
      append_le(payload, v);
    }
  }
}

template <typename T>
T load_le(const unsigned char* bytes);

template <typename T>
void load_all_le(std::vector<T>& out, const unsigned char* bytes, std::size_t count) {
  const std::size_t at = out.size();
  out.resize(at + count);
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(out.data() + at, bytes, count * sizeof(T));
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      out[at + i] = load_le<T>(bytes + i * sizeof(T));
    }
  }
}

template <typename T>
T load_le(const unsigned char* bytes) {
  using U = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint32_t>;
  U bits = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i) {
    bits |= static_cast<U>(bytes[i]) << (8 * i);
  }
  return std::bit_cast<T>(bits);
}

}  // namespace detail

struct Store::Impl {
  std::filesystem::path path;
  std::string name;  // path as text, for messages
  SQLite::Database db;
  int version = 0;
  // The hot path of a live run, prepared once (after migration has made the tables).
  std::optional<SQLite::Statement> insert_block;
  std::map<StreamId, SampleType> stream_types;

  Impl(const std::filesystem::path& file, int flags) : path(file), name(file.string()), db(file.string(), flags) {}

  [[noreturn]] void fail(const std::string& what, const std::exception& e) const {
    if (const auto* sql = dynamic_cast<const SQLite::Exception*>(&e);
        sql && (sql->getErrorCode() & 0xff) == SQLITE_FULL)
      throw StoreFullError(name, what + ": " + e.what() +
                                     " — the disk holding the store is full (or the store reached its size limit); "
                                     "every block committed before this one is intact; free space before the next run");
    throw StoreError(name, what + ": " + e.what());
  }

  void require_json(const std::string& text, const char* field) const {
    if (!nlohmann::json::accept(text)) {
      throw StoreError(name, std::string(field) + ": expected a JSON document, got '" + text + "'");
    }
  }

  SampleType stream_type(StreamId stream) {
    if (auto it = stream_types.find(stream); it != stream_types.end()) {
      return it->second;
    }
    SQLite::Statement q(db, "SELECT sample_type FROM streams WHERE id = ?");
    q.bind(1, stream);
    if (!q.executeStep()) {
      throw StoreError(name, "no stream " + std::to_string(stream));
    }
    auto type = sample_type_from_string(q.getColumn(0).getString());
    if (!type) {
      throw StoreError(name, "stream " + std::to_string(stream) + " has an unknown sample type");
    }
    stream_types.emplace(stream, *type);
    return *type;
  }

  BlockId append(StreamId stream, std::int64_t first_sample, std::int64_t rows, SampleType type,
                 const std::string& payload) {
    if (rows == 0) {
      throw StoreError(name, "stream " + std::to_string(stream) + ": a sample block needs at least one row");
    }
    const SampleType declared = stream_type(stream);
    if (declared != type) {
      throw StoreError(name, "stream " + std::to_string(stream) + " holds " + std::string(to_string(declared)) +
                                 " samples, not " + std::string(to_string(type)));
    }
    try {
      auto& q = *insert_block;
      q.reset();
      q.bind(1, stream);
      q.bind(2, first_sample);
      q.bind(3, rows);
      q.bindNoCopy(4, payload.data(), static_cast<int>(payload.size()));
      q.bind(5, utc_now_iso8601());
      q.exec();
      q.reset();
      q.clearBindings();
      return db.getLastInsertRowid();
    } catch (const SQLite::Exception& e) {
      insert_block->tryReset();
      insert_block->clearBindings();
      fail("stream " + std::to_string(stream) + ": cannot append block at sample " + std::to_string(first_sample), e);
    }
  }

  void migrate() {
    int current = 0;
    if (db.tableExists("schema_version")) {
      SQLite::Statement q(db, "SELECT version FROM schema_version");
      if (!q.executeStep()) {
        throw StoreError(name, "schema_version table is empty: not a rheo store, or damaged");
      }
      current = q.getColumn(0).getInt();
    } else {
      SQLite::Statement q(db, "SELECT count(*) FROM sqlite_schema WHERE type = 'table'");
      q.executeStep();
      if (q.getColumn(0).getInt() > 0) {
        throw StoreError(name, "not a rheo store (has tables but no schema_version)");
      }
    }
    const int target = detail::current_schema_version();
    if (current > target) {
      throw StoreError(name, "written by a newer rheo (schema version " + std::to_string(current) +
                                 "); this rheo reads up to version " + std::to_string(target));
    }
    for (const auto& step : detail::migrations()) {
      if (step.version <= current) {
        continue;
      }
      try {
        SQLite::Transaction tx(db, SQLite::TransactionBehavior::IMMEDIATE);
        db.exec(step.sql);
        SQLite::Statement set(db, "UPDATE schema_version SET version = ?");
        set.bind(1, step.version);
        set.exec();
        SQLite::Statement log(db,
                              "INSERT INTO schema_history (version, description, applied_at, software_version) "
                              "VALUES (?, ?, ?, ?)");
        log.bind(1, step.version);
        log.bind(2, step.description);
        log.bind(3, utc_now_iso8601());
        log.bind(4, software_version());
        log.exec();
        tx.commit();
      } catch (const SQLite::Exception& e) {
        fail("migration to schema version " + std::to_string(step.version) + " failed", e);
      }
      current = step.version;
    }
    version = current;
  }
};

namespace {

int open_flags(const std::filesystem::path& file, const OpenOptions& options) {
  if (options.must_exist && !std::filesystem::exists(file)) {
    throw StoreError(file.string(), "no such store (expected an existing rheo database file)");
  }
  return SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE;
}

void bind_optional(SQLite::Statement& q, int index, const std::optional<std::int64_t>& value) {
  if (value) {
    q.bind(index, *value);
  } else {
    q.bind(index);
  }
}

void bind_optional(SQLite::Statement& q, int index, const std::optional<double>& value) {
  if (value) {
    q.bind(index, *value);
  } else {
    q.bind(index);
  }
}

std::optional<std::int64_t> optional_int(const SQLite::Column& c) {
  if (c.isNull()) {
    return std::nullopt;
  }
  return c.getInt64();
}

std::string or_now(const std::string& stamp) { return stamp.empty() ? utc_now_iso8601() : stamp; }
std::string or_version(const std::string& version) { return version.empty() ? software_version() : version; }

}  // namespace

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::~Store() = default;
Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;

Store Store::open(const std::filesystem::path& file, const OpenOptions& options) {
  const int flags = open_flags(file, options);
  std::unique_ptr<Impl> impl;
  try {
    impl = std::make_unique<Impl>(file, flags);
    auto& db = impl->db;
    db.exec("PRAGMA journal_mode = WAL");
    db.exec(options.sync_full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL");
    db.exec("PRAGMA foreign_keys = ON");
    db.setBusyTimeout(5000);
    if (options.max_size_bytes) {
      const auto page_size = db.execAndGet("PRAGMA page_size").getInt64();
      db.exec("PRAGMA max_page_count = " + std::to_string(std::max<std::uint64_t>(
                                               1, *options.max_size_bytes / static_cast<std::uint64_t>(page_size))));
    }
  } catch (const SQLite::Exception& e) {
    throw StoreError(file.string(), std::string("cannot open as a SQLite database: ") + e.what());
  }
  impl->migrate();
  try {
    impl->insert_block.emplace(impl->db,
                               "INSERT INTO sample_blocks (stream_id, first_sample, row_count, payload, written_at) "
                               "VALUES (?, ?, ?, ?, ?)");
  } catch (const SQLite::Exception& e) {
    impl->fail("cannot prepare statements", e);
  }
  return Store(std::move(impl));
}

const std::filesystem::path& Store::file() const { return impl_->path; }
int Store::schema_version() const { return impl_->version; }

Store::Transaction::Transaction(Store& store) : impl_(store.impl_.get()) {
  try {
    impl_->db.exec("BEGIN IMMEDIATE");
  } catch (const SQLite::Exception& e) {
    impl_->fail("cannot begin a transaction", e);
  }
}

Store::Transaction::~Transaction() {
  if (!open_) {
    return;
  }
  try {
    impl_->db.exec("ROLLBACK");
  } catch (...) {  // a destructor must not throw; SQLite has already rolled back on most errors
  }
}

void Store::Transaction::commit() {
  if (!open_) {
    throw StoreError(impl_->name, "transaction already committed");
  }
  try {
    impl_->db.exec("COMMIT");
    open_ = false;
  } catch (const SQLite::Exception& e) {
    impl_->fail("commit failed", e);
  }
}

RunId Store::begin_run(const RunStart& start) {
  auto& im = *impl_;
  im.require_json(start.metadata_json, "metadata_json");
  if (start.rig.empty()) {
    throw StoreError(im.name, "begin_run: the start record needs a rig id");
  }
  const std::string sha = start.profile_sha256.empty() ? sha256_hex(start.profile_text) : start.profile_sha256;
  if (sha != sha256_hex(start.profile_text)) {
    throw StoreError(im.name, "begin_run: profile_sha256 is not the SHA-256 of profile_text");
  }
  try {
    SQLite::Statement q(im.db,
                        "INSERT INTO runs (rig, profile_text, profile_sha256, plan_text, material, moisture_pct, "
                        "operator, software_version, started_at, seed, metadata_json) "
                        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    q.bind(1, start.rig);
    q.bind(2, start.profile_text);
    q.bind(3, sha);
    q.bind(4, start.plan_text);
    q.bind(5, start.material);
    bind_optional(q, 6, start.moisture_pct);
    q.bind(7, start.operator_name);
    q.bind(8, or_version(start.software_version));
    q.bind(9, or_now(start.started_at));
    bind_optional(q, 10, start.seed);
    q.bind(11, start.metadata_json);
    q.exec();
    return im.db.getLastInsertRowid();
  } catch (const SQLite::Exception& e) {
    im.fail("cannot record the start of a run", e);
  }
}

StreamId Store::add_stream(RunId run, const StreamDescriptor& stream) {
  auto& im = *impl_;
  im.require_json(stream.calibration_json, "calibration_json");
  try {
    SQLite::Statement q(im.db,
                        "INSERT INTO streams (run_id, position, name, unit, sample_type, rate_hz, calibration_json) "
                        "VALUES (?1, (SELECT count(*) FROM streams WHERE run_id = ?1), ?2, ?3, ?4, ?5, ?6)");
    q.bind(1, run);
    q.bind(2, stream.name);
    q.bind(3, stream.unit);
    q.bind(4, std::string(to_string(stream.type)));
    q.bind(5, stream.rate_hz);
    q.bind(6, stream.calibration_json);
    q.exec();
    const StreamId id = im.db.getLastInsertRowid();
    im.stream_types[id] = stream.type;
    return id;
  } catch (const SQLite::Exception& e) {
    im.fail("run " + std::to_string(run) + ": cannot add stream '" + stream.name + "'", e);
  }
}

BlockId Store::append_block(StreamId stream, std::int64_t first_sample, std::span<const double> samples) {
  std::string payload;
  detail::append_all_le(payload, samples);
  return impl_->append(stream, first_sample, static_cast<std::int64_t>(samples.size()), SampleType::f64, payload);
}

BlockId Store::append_block(StreamId stream, std::int64_t first_sample, std::span<const std::int32_t> samples) {
  std::string payload;
  detail::append_all_le(payload, samples);
  return impl_->append(stream, first_sample, static_cast<std::int64_t>(samples.size()), SampleType::i32, payload);
}

BlockId Store::append_block(StreamId stream, std::int64_t first_sample, std::span<const std::string> samples) {
  std::string payload;
  for (const auto& v : samples) {
    if (v.size() > 0xffffffffu) {
      throw StoreError(impl_->name, "text sample longer than 4 GiB");
    }
    detail::append_le(payload, static_cast<std::uint32_t>(v.size()));
    payload += v;
  }
  return impl_->append(stream, first_sample, static_cast<std::int64_t>(samples.size()), SampleType::text, payload);
}

EventId Store::add_event(RunId run, const RunEvent& event) {
  auto& im = *impl_;
  im.require_json(event.payload_json, "payload_json");
  try {
    SQLite::Statement q(im.db,
                        "INSERT INTO events (run_id, sample_index, kind, payload_json, recorded_at) "
                        "VALUES (?, ?, ?, ?, ?)");
    q.bind(1, run);
    q.bind(2, event.sample_index);
    q.bind(3, event.kind);
    q.bind(4, event.payload_json);
    q.bind(5, or_now(event.recorded_at));
    q.exec();
    return im.db.getLastInsertRowid();
  } catch (const SQLite::Exception& e) {
    im.fail("run " + std::to_string(run) + ": cannot add event '" + event.kind + "'", e);
  }
}

void Store::end_run(RunId run, const RunStop& stop) {
  auto& im = *impl_;
  try {
    SQLite::Statement q(im.db, "INSERT INTO run_stops (run_id, exit_status, reason, stopped_at) VALUES (?, ?, ?, ?)");
    q.bind(1, run);
    q.bind(2, std::string(to_string(stop.exit_status)));
    q.bind(3, stop.reason);
    q.bind(4, or_now(stop.stopped_at));
    q.exec();
  } catch (const SQLite::Exception& e) {
    im.fail("run " + std::to_string(run) + ": cannot record the stop", e);
  }
}

std::vector<RunId> Store::mark_unfinished_runs_aborted(std::string_view reason) {
  auto& im = *impl_;
  std::vector<RunId> closed;
  try {
    SQLite::Savepoint sp(im.db, "mark_aborted");
    SQLite::Statement q(im.db, "SELECT id FROM runs WHERE id NOT IN (SELECT run_id FROM run_stops) ORDER BY id");
    while (q.executeStep()) {
      closed.push_back(q.getColumn(0).getInt64());
    }
    SQLite::Statement ins(
        im.db, "INSERT INTO run_stops (run_id, exit_status, reason, stopped_at) VALUES (?, 'aborted', ?, ?)");
    for (RunId id : closed) {
      ins.reset();
      ins.bind(1, id);
      ins.bind(2, std::string(reason));
      ins.bind(3, utc_now_iso8601());
      ins.exec();
    }
    sp.release();
  } catch (const SQLite::Exception& e) {
    im.fail("cannot mark unfinished runs aborted", e);
  }
  return closed;
}

std::vector<RunSummary> Store::list_runs() const {
  auto& im = *impl_;
  std::vector<RunSummary> runs;
  try {
    SQLite::Statement q(im.db,
                        "SELECT r.id, r.rig, r.material, r.moisture_pct, r.started_at, s.exit_status, s.reason, "
                        "s.stopped_at, (SELECT count(*) FROM streams WHERE run_id = r.id), "
                        "(SELECT coalesce(max(b.first_sample + b.row_count), 0) FROM sample_blocks b "
                        " JOIN streams st ON b.stream_id = st.id WHERE st.run_id = r.id) "
                        "FROM runs r LEFT JOIN run_stops s ON s.run_id = r.id ORDER BY r.id");
    while (q.executeStep()) {
      RunSummary r;
      r.id = q.getColumn(0).getInt64();
      r.rig = q.getColumn(1).getString();
      r.material = q.getColumn(2).getString();
      if (!q.getColumn(3).isNull()) {
        r.moisture_pct = q.getColumn(3).getDouble();
      }
      r.started_at = q.getColumn(4).getString();
      if (!q.getColumn(5).isNull()) {
        r.stop = RunStop{exit_status_from_string(q.getColumn(5).getString()).value_or(ExitStatus::failed),
                         q.getColumn(6).getString(), q.getColumn(7).getString()};
      }
      r.stream_count = q.getColumn(8).getInt();
      r.sample_count = q.getColumn(9).getInt64();
      runs.push_back(std::move(r));
    }
  } catch (const SQLite::Exception& e) {
    im.fail("cannot list runs", e);
  }
  return runs;
}

RunStart Store::run_start(RunId run) const {
  auto& im = *impl_;
  try {
    SQLite::Statement q(im.db,
                        "SELECT rig, profile_text, profile_sha256, plan_text, material, moisture_pct, operator, "
                        "software_version, started_at, seed, metadata_json FROM runs WHERE id = ?");
    q.bind(1, run);
    if (!q.executeStep()) {
      throw StoreError(im.name, "no run " + std::to_string(run));
    }
    RunStart s;
    s.rig = q.getColumn(0).getString();
    s.profile_text = q.getColumn(1).getString();
    s.profile_sha256 = q.getColumn(2).getString();
    s.plan_text = q.getColumn(3).getString();
    s.material = q.getColumn(4).getString();
    if (!q.getColumn(5).isNull()) {
      s.moisture_pct = q.getColumn(5).getDouble();
    }
    s.operator_name = q.getColumn(6).getString();
    s.software_version = q.getColumn(7).getString();
    s.started_at = q.getColumn(8).getString();
    s.seed = optional_int(q.getColumn(9));
    s.metadata_json = q.getColumn(10).getString();
    return s;
  } catch (const SQLite::Exception& e) {
    im.fail("cannot read run " + std::to_string(run), e);
  }
}

std::optional<RunStop> Store::run_stop(RunId run) const {
  auto& im = *impl_;
  try {
    SQLite::Statement q(im.db, "SELECT exit_status, reason, stopped_at FROM run_stops WHERE run_id = ?");
    q.bind(1, run);
    if (!q.executeStep()) {
      return std::nullopt;
    }
    return RunStop{exit_status_from_string(q.getColumn(0).getString()).value_or(ExitStatus::failed),
                   q.getColumn(1).getString(), q.getColumn(2).getString()};
  } catch (const SQLite::Exception& e) {
    im.fail("cannot read the stop of run " + std::to_string(run), e);
  }
}

std::vector<Stream> Store::streams(RunId run) const {
  auto& im = *impl_;
  std::vector<Stream> out;
  try {
    SQLite::Statement q(im.db,
                        "SELECT s.id, s.position, s.name, s.unit, s.sample_type, s.rate_hz, s.calibration_json, "
                        "(SELECT coalesce(max(first_sample + row_count), 0) FROM sample_blocks WHERE stream_id = s.id) "
                        "FROM streams s WHERE s.run_id = ? ORDER BY s.position");
    q.bind(1, run);
    while (q.executeStep()) {
      Stream s;
      s.id = q.getColumn(0).getInt64();
      s.run = run;
      s.position = q.getColumn(1).getInt();
      s.descriptor.name = q.getColumn(2).getString();
      s.descriptor.unit = q.getColumn(3).getString();
      s.descriptor.type = sample_type_from_string(q.getColumn(4).getString()).value_or(SampleType::text);
      s.descriptor.rate_hz = q.getColumn(5).getDouble();
      s.descriptor.calibration_json = q.getColumn(6).getString();
      s.sample_count = q.getColumn(7).getInt64();
      out.push_back(std::move(s));
    }
  } catch (const SQLite::Exception& e) {
    im.fail("cannot read the streams of run " + std::to_string(run), e);
  }
  return out;
}

std::vector<RunEvent> Store::events(RunId run) const {
  auto& im = *impl_;
  std::vector<RunEvent> out;
  try {
    SQLite::Statement q(im.db,
                        "SELECT id, sample_index, kind, payload_json, recorded_at FROM events WHERE run_id = ? "
                        "ORDER BY sample_index, id");
    q.bind(1, run);
    while (q.executeStep()) {
      out.push_back(RunEvent{q.getColumn(0).getInt64(), q.getColumn(1).getInt64(), q.getColumn(2).getString(),
                             q.getColumn(3).getString(), q.getColumn(4).getString()});
    }
  } catch (const SQLite::Exception& e) {
    im.fail("cannot read the events of run " + std::to_string(run), e);
  }
  return out;
}

std::vector<BlockInfo> Store::blocks(StreamId stream) const {
  auto& im = *impl_;
  std::vector<BlockInfo> out;
  try {
    SQLite::Statement q(im.db,
                        "SELECT id, first_sample, row_count, length(payload), written_at FROM sample_blocks "
                        "WHERE stream_id = ? ORDER BY first_sample");
    q.bind(1, stream);
    while (q.executeStep()) {
      out.push_back(BlockInfo{q.getColumn(0).getInt64(), q.getColumn(1).getInt64(), q.getColumn(2).getInt64(),
                              q.getColumn(3).getInt64(), q.getColumn(4).getString()});
    }
  } catch (const SQLite::Exception& e) {
    im.fail("cannot read the blocks of stream " + std::to_string(stream), e);
  }
  return out;
}

namespace {

// Walks the blocks of a stream in order, checking that they are contiguous and that each payload
// holds exactly its row count, and hands each payload to `unpack`.
template <typename Unpack>
void for_each_payload(Store::Impl& im, StreamId stream, SampleType expected, Unpack unpack) {
  const SampleType type = im.stream_type(stream);
  if (type != expected) {
    throw StoreError(im.name, "stream " + std::to_string(stream) + " holds " + std::string(to_string(type)) +
                                  " samples, not " + std::string(to_string(expected)));
  }
  try {
    SQLite::Statement q(im.db,
                        "SELECT first_sample, row_count, payload FROM sample_blocks WHERE stream_id = ? "
                        "ORDER BY first_sample");
    q.bind(1, stream);
    std::int64_t next = 0;
    while (q.executeStep()) {
      const std::int64_t first = q.getColumn(0).getInt64();
      const std::int64_t rows = q.getColumn(1).getInt64();
      if (first != next) {
        throw StoreError(im.name, "stream " + std::to_string(stream) + ": block at sample " + std::to_string(first) +
                                      " does not follow sample " + std::to_string(next) + " (damaged store)");
      }
      const auto column = q.getColumn(2);
      const auto* bytes = static_cast<const unsigned char*>(column.getBlob());
      const auto size = static_cast<std::size_t>(column.getBytes());
      if (!unpack(bytes, size, rows)) {
        throw StoreError(im.name, "stream " + std::to_string(stream) + ": block at sample " + std::to_string(first) +
                                      " does not hold " + std::to_string(rows) + " " + std::string(to_string(type)) +
                                      " samples (damaged store)");
      }
      next = first + rows;
    }
  } catch (const SQLite::Exception& e) {
    im.fail("cannot read stream " + std::to_string(stream), e);
  }
}

}  // namespace

std::vector<double> Store::read_f64(StreamId stream) const {
  std::vector<double> out;
  for_each_payload(*impl_, stream, SampleType::f64,
                   [&](const unsigned char* bytes, std::size_t size, std::int64_t rows) {
                     if (size != static_cast<std::size_t>(rows) * 8) {
                       return false;
                     }
                     detail::load_all_le(out, bytes, size / 8);
                     return true;
                   });
  return out;
}

std::vector<std::int32_t> Store::read_i32(StreamId stream) const {
  std::vector<std::int32_t> out;
  for_each_payload(*impl_, stream, SampleType::i32,
                   [&](const unsigned char* bytes, std::size_t size, std::int64_t rows) {
                     if (size != static_cast<std::size_t>(rows) * 4) {
                       return false;
                     }
                     detail::load_all_le(out, bytes, size / 4);
                     return true;
                   });
  return out;
}

std::vector<std::string> Store::read_text(StreamId stream) const {
  std::vector<std::string> out;
  for_each_payload(*impl_, stream, SampleType::text,
                   [&](const unsigned char* bytes, std::size_t size, std::int64_t rows) {
                     std::size_t at = 0;
                     for (std::int64_t r = 0; r < rows; ++r) {
                       if (size - at < 4) {
                         return false;
                       }
                       const auto length = detail::load_le<std::uint32_t>(bytes + at);
                       at += 4;
                       if (size - at < length) {
                         return false;
                       }
                       out.emplace_back(reinterpret_cast<const char*>(bytes + at), length);
                       at += length;
                     }
                     return at == size;
                   });
  return out;
}

ReductionId Store::add_reduction(const ReductionRecord& reduction) {
  auto& im = *impl_;
  im.require_json(reduction.parameters_json, "parameters_json");
  im.require_json(reduction.points_json, "points_json");
  if (reduction.inputs.empty()) {
    throw StoreError(im.name, "add_reduction: a reduction needs at least one input");
  }
  try {
    SQLite::Savepoint sp(im.db, "add_reduction");
    SQLite::Statement q(im.db,
                        "INSERT INTO reductions (parameters_json, points_json, software_version, created_at) "
                        "VALUES (?, ?, ?, ?)");
    q.bind(1, reduction.parameters_json);
    q.bind(2, reduction.points_json);
    q.bind(3, or_version(reduction.software_version));
    q.bind(4, or_now(reduction.created_at));
    q.exec();
    const ReductionId id = im.db.getLastInsertRowid();
    SQLite::Statement in(im.db,
                         "INSERT INTO reduction_inputs (reduction_id, position, run_id, log_source, log_sha256) "
                         "VALUES (?, ?, ?, ?, ?)");
    int position = 0;
    for (const auto& input : reduction.inputs) {
      in.reset();
      in.bind(1, id);
      in.bind(2, position++);
      bind_optional(in, 3, input.run);
      in.bind(4, input.log_source);
      in.bind(5, input.log_sha256);
      in.exec();
    }
    SQLite::Statement visit(
        im.db,
        "INSERT INTO visits (reduction_id, position, log_index, log_source, setpoint_rpm, rep, leg, "
        "visit_in_leg, t_begin_s, t_end_s, t_mid_s, elapsed_s, strain, gamma_dot_per_s, sigma_Pa, "
        "tau_Pa, ratio, ratio_se, row_json) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    position = 0;
    for (const auto& v : reduction.visits) {
      im.require_json(v.row_json, "visits.row_json");
      visit.reset();
      visit.bind(1, id);
      visit.bind(2, position++);
      visit.bind(3, v.log_index);
      visit.bind(4, v.log_source);
      visit.bind(5, v.setpoint_rpm);
      visit.bind(6, v.rep);
      visit.bind(7, v.leg);
      visit.bind(8, v.visit_in_leg);
      visit.bind(9, v.t_begin_s);
      visit.bind(10, v.t_end_s);
      visit.bind(11, v.t_mid_s);
      visit.bind(12, v.elapsed_s);
      visit.bind(13, v.strain);
      visit.bind(14, v.gamma_dot_per_s);
      visit.bind(15, v.sigma_Pa);
      visit.bind(16, v.tau_Pa);
      bind_optional(visit, 17, v.ratio);
      bind_optional(visit, 18, v.ratio_se);
      visit.bind(19, v.row_json);
      visit.exec();
    }
    sp.release();
    return id;
  } catch (const SQLite::Exception& e) {
    im.fail("cannot record a reduction", e);
  }
}

ReductionRecord Store::reduction(ReductionId id) const {
  auto& im = *impl_;
  try {
    SQLite::Statement q(
        im.db, "SELECT parameters_json, points_json, software_version, created_at FROM reductions WHERE id = ?");
    q.bind(1, id);
    if (!q.executeStep()) {
      throw StoreError(im.name, "no reduction " + std::to_string(id));
    }
    ReductionRecord r;
    r.id = id;
    r.parameters_json = q.getColumn(0).getString();
    r.points_json = q.getColumn(1).getString();
    r.software_version = q.getColumn(2).getString();
    r.created_at = q.getColumn(3).getString();
    SQLite::Statement in(im.db,
                         "SELECT run_id, log_source, log_sha256 FROM reduction_inputs WHERE reduction_id = ? "
                         "ORDER BY position");
    in.bind(1, id);
    while (in.executeStep()) {
      r.inputs.push_back(
          InputRef{optional_int(in.getColumn(0)), in.getColumn(1).getString(), in.getColumn(2).getString()});
    }
    SQLite::Statement visit(im.db,
                            "SELECT log_index, log_source, setpoint_rpm, rep, leg, visit_in_leg, t_begin_s, t_end_s, "
                            "t_mid_s, elapsed_s, strain, gamma_dot_per_s, sigma_Pa, tau_Pa, ratio, ratio_se, row_json "
                            "FROM visits WHERE reduction_id = ? ORDER BY position");
    visit.bind(1, id);
    while (visit.executeStep()) {
      VisitRecord v;
      v.log_index = visit.getColumn(0).getInt64();
      v.log_source = visit.getColumn(1).getString();
      v.setpoint_rpm = visit.getColumn(2).getDouble();
      v.rep = visit.getColumn(3).getInt64();
      v.leg = visit.getColumn(4).getString();
      v.visit_in_leg = visit.getColumn(5).getInt64();
      v.t_begin_s = visit.getColumn(6).getDouble();
      v.t_end_s = visit.getColumn(7).getDouble();
      v.t_mid_s = visit.getColumn(8).getDouble();
      v.elapsed_s = visit.getColumn(9).getDouble();
      v.strain = visit.getColumn(10).getDouble();
      v.gamma_dot_per_s = visit.getColumn(11).getDouble();
      v.sigma_Pa = visit.getColumn(12).getDouble();
      v.tau_Pa = visit.getColumn(13).getDouble();
      if (!visit.getColumn(14).isNull()) v.ratio = visit.getColumn(14).getDouble();
      if (!visit.getColumn(15).isNull()) v.ratio_se = visit.getColumn(15).getDouble();
      v.row_json = visit.getColumn(16).getString();
      r.visits.push_back(std::move(v));
    }
    return r;
  } catch (const SQLite::Exception& e) {
    im.fail("cannot read reduction " + std::to_string(id), e);
  }
}

std::vector<ReductionId> Store::reductions_of_run(RunId run) const {
  auto& im = *impl_;
  std::vector<ReductionId> out;
  try {
    SQLite::Statement q(im.db,
                        "SELECT DISTINCT reduction_id FROM reduction_inputs WHERE run_id = ? ORDER BY reduction_id");
    q.bind(1, run);
    while (q.executeStep()) {
      out.push_back(q.getColumn(0).getInt64());
    }
  } catch (const SQLite::Exception& e) {
    im.fail("cannot list the reductions of run " + std::to_string(run), e);
  }
  return out;
}

SimulationId Store::add_simulation(const SimulationRecord& simulation) {
  auto& im = *impl_;
  im.require_json(simulation.parameters_json, "parameters_json");
  im.require_json(simulation.result_json, "result_json");
  try {
    SQLite::Statement q(im.db,
                        "INSERT INTO simulations (kind, parameters_json, seed, result_json, run_id, profile_sha256, "
                        "software_version, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    q.bind(1, simulation.kind);
    q.bind(2, simulation.parameters_json);
    bind_optional(q, 3, simulation.seed);
    q.bind(4, simulation.result_json);
    bind_optional(q, 5, simulation.run);
    q.bind(6, simulation.profile_sha256);
    q.bind(7, or_version(simulation.software_version));
    q.bind(8, or_now(simulation.created_at));
    q.exec();
    return im.db.getLastInsertRowid();
  } catch (const SQLite::Exception& e) {
    im.fail("cannot record a simulation of kind '" + simulation.kind + "'", e);
  }
}

SimulationRecord Store::simulation(SimulationId id) const {
  auto& im = *impl_;
  try {
    SQLite::Statement q(im.db,
                        "SELECT kind, parameters_json, seed, result_json, run_id, profile_sha256, software_version, "
                        "created_at FROM simulations WHERE id = ?");
    q.bind(1, id);
    if (!q.executeStep()) {
      throw StoreError(im.name, "no simulation " + std::to_string(id));
    }
    SimulationRecord s;
    s.id = id;
    s.kind = q.getColumn(0).getString();
    s.parameters_json = q.getColumn(1).getString();
    s.seed = optional_int(q.getColumn(2));
    s.result_json = q.getColumn(3).getString();
    s.run = optional_int(q.getColumn(4));
    s.profile_sha256 = q.getColumn(5).getString();
    s.software_version = q.getColumn(6).getString();
    s.created_at = q.getColumn(7).getString();
    return s;
  } catch (const SQLite::Exception& e) {
    im.fail("cannot read simulation " + std::to_string(id), e);
  }
}

Store::Counts Store::counts() const {
  auto& im = *impl_;
  Counts c;
  try {
    SQLite::Statement q(im.db,
                        "SELECT (SELECT count(*) FROM runs), (SELECT count(*) FROM reductions), "
                        "(SELECT count(*) FROM simulations), (SELECT count(*) FROM fits), "
                        "(SELECT count(*) FROM diagnoses)");
    if (q.executeStep()) {
      c.runs = q.getColumn(0).getInt64();
      c.reductions = q.getColumn(1).getInt64();
      c.simulations = q.getColumn(2).getInt64();
      c.fits = q.getColumn(3).getInt64();
      c.diagnoses = q.getColumn(4).getInt64();
    }
  } catch (const SQLite::Exception& e) {
    im.fail("cannot count the records", e);
  }
  return c;
}

std::vector<SimulationId> Store::list_simulations() const {
  auto& im = *impl_;
  std::vector<SimulationId> out;
  try {
    SQLite::Statement q(im.db, "SELECT id FROM simulations ORDER BY id");
    while (q.executeStep()) {
      out.push_back(q.getColumn(0).getInt64());
    }
  } catch (const SQLite::Exception& e) {
    im.fail("cannot list simulations", e);
  }
  return out;
}

FitId Store::add_fit(const FitRecord& fit) {
  auto& im = *impl_;
  im.require_json(fit.parameters_json, "parameters_json");
  im.require_json(fit.result_json, "result_json");
  try {
    SQLite::Statement q(im.db,
                        "INSERT INTO fits (model, reduction_id, simulation_id, parameters_json, result_json, "
                        "software_version, created_at) VALUES (?, ?, ?, ?, ?, ?, ?)");
    q.bind(1, fit.model);
    bind_optional(q, 2, fit.reduction);
    bind_optional(q, 3, fit.simulation);
    q.bind(4, fit.parameters_json);
    q.bind(5, fit.result_json);
    q.bind(6, or_version(fit.software_version));
    q.bind(7, or_now(fit.created_at));
    q.exec();
    return im.db.getLastInsertRowid();
  } catch (const SQLite::Exception& e) {
    im.fail("cannot record a fit of model '" + fit.model + "'", e);
  }
}

FitRecord Store::fit(FitId id) const {
  auto& im = *impl_;
  try {
    SQLite::Statement q(im.db,
                        "SELECT model, reduction_id, simulation_id, parameters_json, result_json, software_version, "
                        "created_at FROM fits WHERE id = ?");
    q.bind(1, id);
    if (!q.executeStep()) {
      throw StoreError(im.name, "no fit " + std::to_string(id));
    }
    FitRecord f;
    f.id = id;
    f.model = q.getColumn(0).getString();
    f.reduction = optional_int(q.getColumn(1));
    f.simulation = optional_int(q.getColumn(2));
    f.parameters_json = q.getColumn(3).getString();
    f.result_json = q.getColumn(4).getString();
    f.software_version = q.getColumn(5).getString();
    f.created_at = q.getColumn(6).getString();
    return f;
  } catch (const SQLite::Exception& e) {
    im.fail("cannot read fit " + std::to_string(id), e);
  }
}

DiagnosisId Store::add_diagnosis(const DiagnosisRecord& diagnosis) {
  auto& im = *impl_;
  im.require_json(diagnosis.parameters_json, "parameters_json");
  im.require_json(diagnosis.report_json, "report_json");
  try {
    SQLite::Statement q(im.db,
                        "INSERT INTO diagnoses (run_id, reduction_id, simulation_id, baseline_fit_id, parameters_json, "
                        "report_json, software_version, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    bind_optional(q, 1, diagnosis.run);
    bind_optional(q, 2, diagnosis.reduction);
    bind_optional(q, 3, diagnosis.simulation);
    bind_optional(q, 4, diagnosis.baseline_fit);
    q.bind(5, diagnosis.parameters_json);
    q.bind(6, diagnosis.report_json);
    q.bind(7, or_version(diagnosis.software_version));
    q.bind(8, or_now(diagnosis.created_at));
    q.exec();
    return im.db.getLastInsertRowid();
  } catch (const SQLite::Exception& e) {
    im.fail("cannot record a diagnosis", e);
  }
}

DiagnosisRecord Store::diagnosis(DiagnosisId id) const {
  auto& im = *impl_;
  try {
    SQLite::Statement q(im.db,
                        "SELECT run_id, reduction_id, simulation_id, baseline_fit_id, parameters_json, report_json, "
                        "software_version, created_at FROM diagnoses WHERE id = ?");
    q.bind(1, id);
    if (!q.executeStep()) {
      throw StoreError(im.name, "no diagnosis " + std::to_string(id));
    }
    DiagnosisRecord d;
    d.id = id;
    d.run = optional_int(q.getColumn(0));
    d.reduction = optional_int(q.getColumn(1));
    d.simulation = optional_int(q.getColumn(2));
    d.baseline_fit = optional_int(q.getColumn(3));
    d.parameters_json = q.getColumn(4).getString();
    d.report_json = q.getColumn(5).getString();
    d.software_version = q.getColumn(6).getString();
    d.created_at = q.getColumn(7).getString();
    return d;
  } catch (const SQLite::Exception& e) {
    im.fail("cannot read diagnosis " + std::to_string(id), e);
  }
}

}  // namespace rheo::store
