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
#include "store/columns.hpp"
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

namespace {

std::string or_now(const std::string& stamp) { return stamp.empty() ? utc_now_iso8601() : stamp; }
std::string or_version(const std::string& version) { return version.empty() ? software_version() : version; }

}  // namespace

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

  void require_json(const std::string& text, const std::string& field) const {
    if (!nlohmann::json::accept(text)) {
      throw StoreError(name, field + ": expected a JSON document, got '" + text + "'");
    }
  }

  // records.hpp: a member named *_json holds a JSON document. The message names table.column.
  template <typename Record>
  void require_json_members(const detail::Table<Record>& table, const Record& record) const {
    for (const auto& column : table.columns) {
      if (column.text && column.name.ends_with("_json")) {
        require_json(*column.text(record), std::string(table.name) + "." + std::string(column.name));
      }
    }
  }

  // A derived record that is one row (simulation, fit, diagnosis): checked, given the software
  // version and the time when those are empty, and inserted.
  template <typename Record>
  std::int64_t insert_record(const detail::Table<Record>& table, const Record& record, const std::string& what) {
    require_json_members(table, record);
    Record row = record;
    row.software_version = or_version(record.software_version);
    row.created_at = or_now(record.created_at);
    try {
      SQLite::Statement q(db, detail::insert_sql(table));
      detail::bind_members(q, 1, table, row);
      q.exec();
      return db.getLastInsertRowid();
    } catch (const SQLite::Exception& e) {
      fail(what, e);
    }
  }

  template <typename Record>
  Record read_record(const detail::Table<Record>& table, std::int64_t id, const std::string& noun) {
    try {
      SQLite::Statement q(
          db, "SELECT " + detail::read_columns(table) + " FROM " + std::string(table.name) + " WHERE id = ?");
      q.bind(1, id);
      if (!q.executeStep()) {
        throw StoreError(name, "no " + noun + " " + std::to_string(id));
      }
      Record record;
      detail::read_members(q, 0, table, record);
      return record;
    } catch (const SQLite::Exception& e) {
      fail("cannot read " + noun + " " + std::to_string(id), e);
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
      q.bindNoCopy(2, payload.data(), static_cast<int>(payload.size()));
      detail::bind_members(q, 3, detail::sample_blocks_table,
                           BlockInfo{.first_sample = first_sample, .row_count = rows, .written_at = utc_now_iso8601()});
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

  void migrate(bool read_only) {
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
    if (read_only && current < target) {
      throw StoreError(name, "schema version " + std::to_string(current) + ", and this rheo needs version " +
                                 std::to_string(target) +
                                 ", which it cannot migrate to while reading only: open the store once with a "
                                 "command that may write to it (rheo runs --db FILE migrates it), or copy it somewhere "
                                 "writable");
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
  if ((options.must_exist || options.read_only) && !std::filesystem::exists(file)) {
    throw StoreError(file.string(), "no such store (expected an existing rheo database file)");
  }
  return options.read_only ? SQLite::OPEN_READONLY : SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE;
}

const std::string& insert_stop_sql() {
  static const std::string sql = detail::insert_sql(detail::run_stops_table, {"run_id"});
  return sql;
}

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
    if (!options.read_only) {
      db.exec("PRAGMA journal_mode = WAL");
      db.exec(options.sync_full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL");
    }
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
  impl->migrate(options.read_only);
  try {
    impl->insert_block.emplace(impl->db, detail::insert_sql(detail::sample_blocks_table, {"stream_id", "payload"}));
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
  im.require_json_members(detail::runs_table, start);
  if (start.rig.empty()) {
    throw StoreError(im.name, "begin_run: the start record needs a rig id");
  }
  const std::string sha = start.profile_sha256.empty() ? sha256_hex(start.profile_text) : start.profile_sha256;
  if (sha != sha256_hex(start.profile_text)) {
    throw StoreError(im.name, "begin_run: profile_sha256 is not the SHA-256 of profile_text");
  }
  RunStart row = start;
  row.profile_sha256 = sha;
  row.software_version = or_version(start.software_version);
  row.started_at = or_now(start.started_at);
  try {
    static const std::string sql = detail::insert_sql(detail::runs_table);
    SQLite::Statement q(im.db, sql);
    detail::bind_members(q, 1, detail::runs_table, row);
    q.exec();
    return im.db.getLastInsertRowid();
  } catch (const SQLite::Exception& e) {
    im.fail("cannot record the start of a run", e);
  }
}

StreamId Store::add_stream(RunId run, const StreamDescriptor& stream) {
  auto& im = *impl_;
  im.require_json_members(detail::streams_table, stream);
  try {
    // The position is counted in the same statement, so that two writers cannot take the same.
    static const std::string sql = "INSERT INTO streams (run_id, position, " +
                                   detail::written_columns(detail::streams_table) +
                                   ") VALUES (?1, (SELECT count(*) FROM streams WHERE run_id = ?1), " +
                                   detail::parameters(2, detail::written_count(detail::streams_table)) + ")";
    SQLite::Statement q(im.db, sql);
    q.bind(1, run);
    detail::bind_members(q, 2, detail::streams_table, stream);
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
  im.require_json_members(detail::events_table, event);
  RunEvent row = event;
  row.recorded_at = or_now(event.recorded_at);
  try {
    static const std::string sql = detail::insert_sql(detail::events_table, {"run_id"});
    SQLite::Statement q(im.db, sql);
    q.bind(1, run);
    detail::bind_members(q, 2, detail::events_table, row);
    q.exec();
    return im.db.getLastInsertRowid();
  } catch (const SQLite::Exception& e) {
    im.fail("run " + std::to_string(run) + ": cannot add event '" + event.kind + "'", e);
  }
}

void Store::end_run(RunId run, const RunStop& stop) {
  auto& im = *impl_;
  RunStop row = stop;
  row.stopped_at = or_now(stop.stopped_at);
  try {
    SQLite::Statement q(im.db, insert_stop_sql());
    q.bind(1, run);
    detail::bind_members(q, 2, detail::run_stops_table, row);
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
    SQLite::Statement ins(im.db, insert_stop_sql());
    for (RunId id : closed) {
      ins.reset();
      ins.bind(1, id);
      detail::bind_members(ins, 2, detail::run_stops_table,
                           RunStop{ExitStatus::aborted, std::string(reason), utc_now_iso8601()});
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
  // A summary names the few start columns it shows; the stop record is read whole, NULL when the
  // run has none.
  constexpr int stop_at = 5;
  const int counts_at = stop_at + static_cast<int>(detail::members_read(detail::run_stops_table));
  try {
    static const std::string sql = "SELECT r.id, r.rig, r.material, r.moisture_pct, r.started_at, " +
                                   detail::read_columns(detail::run_stops_table, "s.") +
                                   ", (SELECT count(*) FROM streams WHERE run_id = r.id), "
                                   "(SELECT coalesce(max(b.first_sample + b.row_count), 0) FROM sample_blocks b "
                                   " JOIN streams st ON b.stream_id = st.id WHERE st.run_id = r.id) "
                                   "FROM runs r LEFT JOIN run_stops s ON s.run_id = r.id ORDER BY r.id";
    SQLite::Statement q(im.db, sql);
    while (q.executeStep()) {
      RunSummary r;
      r.id = q.getColumn(0).getInt64();
      r.rig = q.getColumn(1).getString();
      r.material = q.getColumn(2).getString();
      detail::read_value(q.getColumn(3), r.moisture_pct);
      r.started_at = q.getColumn(4).getString();
      if (!q.getColumn(stop_at).isNull()) {
        detail::read_members(q, stop_at, detail::run_stops_table, r.stop.emplace());
      }
      r.stream_count = q.getColumn(counts_at).getInt();
      r.sample_count = q.getColumn(counts_at + 1).getInt64();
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
    static const std::string sql = "SELECT " + detail::read_columns(detail::runs_table) + " FROM runs WHERE id = ?";
    SQLite::Statement q(im.db, sql);
    q.bind(1, run);
    if (!q.executeStep()) {
      throw StoreError(im.name, "no run " + std::to_string(run));
    }
    RunStart s;
    detail::read_members(q, 0, detail::runs_table, s);
    return s;
  } catch (const SQLite::Exception& e) {
    im.fail("cannot read run " + std::to_string(run), e);
  }
}

std::optional<RunStop> Store::run_stop(RunId run) const {
  auto& im = *impl_;
  try {
    static const std::string sql =
        "SELECT " + detail::read_columns(detail::run_stops_table) + " FROM run_stops WHERE run_id = ?";
    SQLite::Statement q(im.db, sql);
    q.bind(1, run);
    if (!q.executeStep()) {
      return std::nullopt;
    }
    RunStop stop;
    detail::read_members(q, 0, detail::run_stops_table, stop);
    return stop;
  } catch (const SQLite::Exception& e) {
    im.fail("cannot read the stop of run " + std::to_string(run), e);
  }
}

std::vector<Stream> Store::streams(RunId run) const {
  auto& im = *impl_;
  std::vector<Stream> out;
  try {
    static const std::string sql =
        "SELECT s.id, s.position, " + detail::read_columns(detail::streams_table, "s.") +
        ", (SELECT coalesce(max(first_sample + row_count), 0) FROM sample_blocks WHERE stream_id = s.id) "
        "FROM streams s WHERE s.run_id = ? ORDER BY s.position";
    SQLite::Statement q(im.db, sql);
    q.bind(1, run);
    while (q.executeStep()) {
      Stream s;
      s.id = q.getColumn(0).getInt64();
      s.run = run;
      s.position = q.getColumn(1).getInt();
      const int next = detail::read_members(q, 2, detail::streams_table, s.descriptor);
      s.sample_count = q.getColumn(next).getInt64();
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
    static const std::string sql = "SELECT " + detail::read_columns(detail::events_table) +
                                   " FROM events WHERE run_id = ? ORDER BY sample_index, id";
    SQLite::Statement q(im.db, sql);
    q.bind(1, run);
    while (q.executeStep()) {
      detail::read_members(q, 0, detail::events_table, out.emplace_back());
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
    static const std::string sql = "SELECT " + detail::read_columns(detail::sample_blocks_table) +
                                   " FROM sample_blocks WHERE stream_id = ? ORDER BY first_sample";
    SQLite::Statement q(im.db, sql);
    q.bind(1, stream);
    while (q.executeStep()) {
      detail::read_members(q, 0, detail::sample_blocks_table, out.emplace_back());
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
  im.require_json_members(detail::reductions_table, reduction);
  if (reduction.inputs.empty()) {
    throw StoreError(im.name, "add_reduction: a reduction needs at least one input");
  }
  ReductionRecord row = reduction;  // the copy of the visits is small beside their INSERTs
  row.software_version = or_version(reduction.software_version);
  row.created_at = or_now(reduction.created_at);
  try {
    SQLite::Savepoint sp(im.db, "add_reduction");
    static const std::string sql = detail::insert_sql(detail::reductions_table);
    SQLite::Statement q(im.db, sql);
    detail::bind_members(q, 1, detail::reductions_table, row);
    q.exec();
    const ReductionId id = im.db.getLastInsertRowid();
    static const std::string input_sql =
        detail::insert_sql(detail::reduction_inputs_table, {"reduction_id", "position"});
    SQLite::Statement in(im.db, input_sql);
    int position = 0;
    for (const auto& input : reduction.inputs) {
      in.reset();
      in.bind(1, id);
      in.bind(2, position++);
      detail::bind_members(in, 3, detail::reduction_inputs_table, input);
      in.exec();
    }
    static const std::string visit_sql = detail::insert_sql(detail::visits_table, {"reduction_id", "position"});
    SQLite::Statement visit(im.db, visit_sql);
    position = 0;
    for (const auto& v : reduction.visits) {
      im.require_json_members(detail::visits_table, v);
      visit.reset();
      visit.bind(1, id);
      visit.bind(2, position++);
      detail::bind_members(visit, 3, detail::visits_table, v);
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
    static const std::string sql =
        "SELECT " + detail::read_columns(detail::reductions_table) + " FROM reductions WHERE id = ?";
    SQLite::Statement q(im.db, sql);
    q.bind(1, id);
    if (!q.executeStep()) {
      throw StoreError(im.name, "no reduction " + std::to_string(id));
    }
    ReductionRecord r;
    detail::read_members(q, 0, detail::reductions_table, r);
    static const std::string input_sql = "SELECT " + detail::read_columns(detail::reduction_inputs_table) +
                                         " FROM reduction_inputs WHERE reduction_id = ? ORDER BY position";
    SQLite::Statement in(im.db, input_sql);
    in.bind(1, id);
    while (in.executeStep()) {
      detail::read_members(in, 0, detail::reduction_inputs_table, r.inputs.emplace_back());
    }
    static const std::string visit_sql = "SELECT " + detail::read_columns(detail::visits_table) +
                                         " FROM visits WHERE reduction_id = ? ORDER BY position";
    SQLite::Statement visit(im.db, visit_sql);
    visit.bind(1, id);
    while (visit.executeStep()) {
      detail::read_members(visit, 0, detail::visits_table, r.visits.emplace_back());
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
  return impl_->insert_record(detail::simulations_table, simulation,
                              "cannot record a simulation of kind '" + simulation.kind + "'");
}

SimulationRecord Store::simulation(SimulationId id) const {
  return impl_->read_record(detail::simulations_table, id, "simulation");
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
  return impl_->insert_record(detail::fits_table, fit, "cannot record a fit of model '" + fit.model + "'");
}

FitRecord Store::fit(FitId id) const { return impl_->read_record(detail::fits_table, id, "fit"); }

DiagnosisId Store::add_diagnosis(const DiagnosisRecord& diagnosis) {
  return impl_->insert_record(detail::diagnoses_table, diagnosis, "cannot record a diagnosis");
}

DiagnosisRecord Store::diagnosis(DiagnosisId id) const {
  return impl_->read_record(detail::diagnoses_table, id, "diagnosis");
}

}  // namespace rheo::store
