#include "store/schema.hpp"

#include <array>

namespace rheo::store::detail {
namespace {

// Version 1: the run model (start, streams, sample blocks, events, stop) and the first derived
// records (reductions, simulations). Raw records are immutable: triggers refuse UPDATE and
// DELETE, refuse a block that does not continue its stream, and refuse anything added to a run
// after its stop record.
constexpr const char* schema_v1 = R"sql(
CREATE TABLE schema_version (version INTEGER NOT NULL);
INSERT INTO schema_version (version) VALUES (0);
CREATE TABLE schema_history (
  version INTEGER PRIMARY KEY,
  description TEXT NOT NULL,
  applied_at TEXT NOT NULL,
  software_version TEXT NOT NULL
);

CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  rig TEXT NOT NULL,
  profile_text TEXT NOT NULL,
  profile_sha256 TEXT NOT NULL CHECK (length(profile_sha256) = 64),
  plan_text TEXT NOT NULL,
  material TEXT NOT NULL,
  moisture_pct REAL,
  operator TEXT NOT NULL,
  software_version TEXT NOT NULL,
  started_at TEXT NOT NULL,
  seed INTEGER,
  metadata_json TEXT NOT NULL CHECK (json_valid(metadata_json))
);

CREATE TABLE streams (
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs(id),
  position INTEGER NOT NULL,
  name TEXT NOT NULL CHECK (name <> ''),
  unit TEXT NOT NULL,
  sample_type TEXT NOT NULL CHECK (sample_type IN ('f64', 'i32', 'text')),
  rate_hz REAL NOT NULL,
  calibration_json TEXT NOT NULL CHECK (json_valid(calibration_json)),
  UNIQUE (run_id, name),
  UNIQUE (run_id, position)
);

CREATE TABLE sample_blocks (
  id INTEGER PRIMARY KEY,
  stream_id INTEGER NOT NULL REFERENCES streams(id),
  first_sample INTEGER NOT NULL CHECK (first_sample >= 0),
  row_count INTEGER NOT NULL CHECK (row_count > 0),
  payload BLOB NOT NULL,
  written_at TEXT NOT NULL,
  UNIQUE (stream_id, first_sample)
);

CREATE TABLE events (
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs(id),
  sample_index INTEGER NOT NULL,
  kind TEXT NOT NULL CHECK (kind <> ''),
  payload_json TEXT NOT NULL CHECK (json_valid(payload_json)),
  recorded_at TEXT NOT NULL
);
CREATE INDEX events_by_run ON events (run_id, sample_index, id);

CREATE TABLE run_stops (
  run_id INTEGER PRIMARY KEY REFERENCES runs(id),
  exit_status TEXT NOT NULL CHECK (exit_status IN ('success', 'failed', 'aborted')),
  reason TEXT NOT NULL,
  stopped_at TEXT NOT NULL
);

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

CREATE TABLE reductions (
  id INTEGER PRIMARY KEY,
  parameters_json TEXT NOT NULL CHECK (json_valid(parameters_json)),
  points_json TEXT NOT NULL CHECK (json_valid(points_json)),
  software_version TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE TABLE reduction_inputs (
  reduction_id INTEGER NOT NULL REFERENCES reductions(id),
  position INTEGER NOT NULL,
  run_id INTEGER REFERENCES runs(id),
  log_source TEXT NOT NULL,
  log_sha256 TEXT NOT NULL,
  CHECK (run_id IS NOT NULL OR log_source <> ''),
  PRIMARY KEY (reduction_id, position)
);

CREATE TABLE simulations (
  id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL CHECK (kind <> ''),
  parameters_json TEXT NOT NULL CHECK (json_valid(parameters_json)),
  seed INTEGER,
  result_json TEXT NOT NULL CHECK (json_valid(result_json)),
  run_id INTEGER REFERENCES runs(id),
  profile_sha256 TEXT NOT NULL,
  software_version TEXT NOT NULL,
  created_at TEXT NOT NULL
);
)sql";

// Version 2: fits of models to reduced points or simulations, and diagnoses built on them.
constexpr const char* schema_v2 = R"sql(
CREATE TABLE fits (
  id INTEGER PRIMARY KEY,
  model TEXT NOT NULL CHECK (model <> ''),
  reduction_id INTEGER REFERENCES reductions(id),
  simulation_id INTEGER REFERENCES simulations(id),
  parameters_json TEXT NOT NULL CHECK (json_valid(parameters_json)),
  result_json TEXT NOT NULL CHECK (json_valid(result_json)),
  software_version TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE TABLE diagnoses (
  id INTEGER PRIMARY KEY,
  run_id INTEGER REFERENCES runs(id),
  reduction_id INTEGER REFERENCES reductions(id),
  simulation_id INTEGER REFERENCES simulations(id),
  baseline_fit_id INTEGER REFERENCES fits(id),
  parameters_json TEXT NOT NULL CHECK (json_valid(parameters_json)),
  report_json TEXT NOT NULL CHECK (json_valid(report_json)),
  software_version TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE INDEX reduction_inputs_by_run ON reduction_inputs (run_id);
)sql";

// Version 3: the visits of a reduction (reduction/visits.hpp), one row per steady window of a
// work segment. The axes the diagnosis looks along are columns, so that they can be queried and
// indexed; the whole row (every channel, the tares, the spectrum) is row_json.
constexpr const char* schema_v3 = R"sql(
CREATE TABLE visits (
  reduction_id INTEGER NOT NULL REFERENCES reductions(id),
  position INTEGER NOT NULL CHECK (position >= 0),
  log_index INTEGER NOT NULL CHECK (log_index >= 0),
  log_source TEXT NOT NULL,
  setpoint_rpm REAL NOT NULL,
  rep INTEGER NOT NULL,
  leg TEXT NOT NULL CHECK (leg IN ('up', 'down', 'single')),
  visit_in_leg INTEGER NOT NULL CHECK (visit_in_leg >= 0),
  t_begin_s REAL NOT NULL,
  t_end_s REAL NOT NULL CHECK (t_end_s >= t_begin_s),
  t_mid_s REAL NOT NULL,
  elapsed_s REAL NOT NULL,
  strain REAL NOT NULL,
  gamma_dot_per_s REAL NOT NULL,
  sigma_Pa REAL NOT NULL,
  tau_Pa REAL NOT NULL,
  ratio REAL,
  ratio_se REAL,
  row_json TEXT NOT NULL CHECK (json_valid(row_json)),
  PRIMARY KEY (reduction_id, position)
);
)sql";

constexpr std::array<Migration, 3> all_migrations{{
    {1, "run model (start, streams, sample blocks, events, stop); reductions; simulations", schema_v1},
    {2, "fits and diagnoses", schema_v2},
    {3, "visits of a reduction", schema_v3},
}};

}  // namespace

std::span<const Migration> migrations() { return all_migrations; }
int current_schema_version() { return all_migrations.back().version; }

}  // namespace rheo::store::detail
