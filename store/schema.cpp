#include "store/schema.hpp"

#include <string>
#include <vector>

#include "store/columns.hpp"

namespace rheo::store::detail {
namespace {

// Version 1: the run model (start, streams, sample blocks, events, stop) and the first derived
// records (reductions, simulations). Raw records are immutable: triggers refuse UPDATE and
// DELETE, refuse a block that does not continue its stream, and refuse anything added to a run
// after its stop record. The record tables' CREATE TABLE text comes from store/columns.hpp, laid
// out as this migration first wrote it; the statements here are in the order first released.
constexpr const char* bookkeeping_v1 = R"sql(
CREATE TABLE schema_version (version INTEGER NOT NULL);
INSERT INTO schema_version (version) VALUES (0);
CREATE TABLE schema_history (
  version INTEGER PRIMARY KEY,
  description TEXT NOT NULL,
  applied_at TEXT NOT NULL,
  software_version TEXT NOT NULL
);
)sql";

constexpr const char* events_index_v1 = "CREATE INDEX events_by_run ON events (run_id, sample_index, id);\n";

constexpr const char* raw_data_triggers_v1 = R"sql(
CREATE TRIGGER runs_no_update BEFORE UPDATE ON runs
BEGIN SELECT RAISE(ABORT, 'raw data is immutable: a start record is never changed'); END;
CREATE TRIGGER runs_no_delete BEFORE DELETE ON runs
BEGIN SELECT RAISE(ABORT, 'raw data is immutable: a run is never deleted'); END;
CREATE TRIGGER streams_no_update BEFORE UPDATE ON streams
BEGIN SELECT RAISE(ABORT, 'raw data is immutable: a stream descriptor is never changed'); END;
CREATE TRIGGER streams_no_delete BEFORE DELETE ON streams
BEGIN SELECT RAISE(ABORT, 'raw data is immutable: a stream is never deleted'); END;
CREATE TRIGGER sample_blocks_no_update BEFORE UPDATE ON sample_blocks
BEGIN SELECT RAISE(ABORT, 'raw data is immutable: sample blocks are append-only'); END;
CREATE TRIGGER sample_blocks_no_delete BEFORE DELETE ON sample_blocks
BEGIN SELECT RAISE(ABORT, 'raw data is immutable: sample blocks are append-only'); END;
CREATE TRIGGER events_no_update BEFORE UPDATE ON events
BEGIN SELECT RAISE(ABORT, 'raw data is immutable: events are append-only'); END;
CREATE TRIGGER events_no_delete BEFORE DELETE ON events
BEGIN SELECT RAISE(ABORT, 'raw data is immutable: events are append-only'); END;
CREATE TRIGGER run_stops_no_update BEFORE UPDATE ON run_stops
BEGIN SELECT RAISE(ABORT, 'raw data is immutable: a stop record is never changed'); END;
CREATE TRIGGER run_stops_no_delete BEFORE DELETE ON run_stops
BEGIN SELECT RAISE(ABORT, 'raw data is immutable: a stop record is never deleted'); END;

CREATE TRIGGER sample_blocks_continue_stream BEFORE INSERT ON sample_blocks
WHEN NEW.first_sample <> coalesce((SELECT first_sample + row_count FROM sample_blocks
                                   WHERE stream_id = NEW.stream_id
                                   ORDER BY first_sample DESC LIMIT 1), 0)
BEGIN SELECT RAISE(ABORT, 'sample block does not continue its stream'); END;
CREATE TRIGGER sample_blocks_not_after_stop BEFORE INSERT ON sample_blocks
WHEN EXISTS (SELECT 1 FROM streams JOIN run_stops ON run_stops.run_id = streams.run_id
             WHERE streams.id = NEW.stream_id)
BEGIN SELECT RAISE(ABORT, 'run has a stop record: no more sample blocks'); END;
CREATE TRIGGER streams_not_after_stop BEFORE INSERT ON streams
WHEN EXISTS (SELECT 1 FROM run_stops WHERE run_id = NEW.run_id)
BEGIN SELECT RAISE(ABORT, 'run has a stop record: no more streams'); END;
CREATE TRIGGER events_not_after_stop BEFORE INSERT ON events
WHEN EXISTS (SELECT 1 FROM run_stops WHERE run_id = NEW.run_id)
BEGIN SELECT RAISE(ABORT, 'run has a stop record: no more events'); END;
)sql";

std::string schema_v1() {
  return bookkeeping_v1 + create_table_sql(runs_table) + create_table_sql(streams_table) +
         create_table_sql(sample_blocks_table) + create_table_sql(events_table) + events_index_v1 +
         create_table_sql(run_stops_table) + raw_data_triggers_v1 + create_table_sql(reductions_table) +
         create_table_sql(reduction_inputs_table) + create_table_sql(simulations_table);
}

// Version 2: fits of models to reduced points or simulations, and diagnoses built on them.
std::string schema_v2() {
  return create_table_sql(fits_table) + create_table_sql(diagnoses_table) +
         "CREATE INDEX reduction_inputs_by_run ON reduction_inputs (run_id);\n";
}

// Version 3: the visits of a reduction (reduction/visits.hpp), one row per steady window of a
// work segment. The axes the diagnosis looks along are columns, so that they can be queried and
// indexed; the whole row (every channel, the tares, the spectrum) is row_json.
std::string schema_v3() { return create_table_sql(visits_table); }

// What migration `version` does beyond its own statements: the columns store/columns.hpp says it
// adds to tables made earlier.
std::string columns_added_in(int version) {
  std::string sql;
  for_each_table([&](const auto& table) { sql += add_columns_sql(table, version); });
  return sql;
}

std::vector<Migration> all_migrations() {
  std::vector<Migration> steps{
      {1, "run model (start, streams, sample blocks, events, stop); reductions; simulations", schema_v1()},
      {2, "fits and diagnoses", schema_v2()},
      {3, "visits of a reduction", schema_v3()},
  };
  for (auto& step : steps) {
    step.sql += columns_added_in(step.version);
  }
  return steps;
}

}  // namespace

std::span<const Migration> migrations() {
  static const std::vector<Migration> built = all_migrations();
  return built;
}
int current_schema_version() { return migrations().back().version; }

}  // namespace rheo::store::detail
