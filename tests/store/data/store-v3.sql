-- A rheo store at schema version 3 exactly as rheo wrote it before the column lists moved into
-- store/columns.hpp: the three migrations' DDL copied verbatim from the schema.cpp of that time
-- (commit 752c9d8), then one row in every record table with a distinct value in every column.
-- test_store checks that a store made today has the same schema text, and that these rows read
-- back field by field.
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

UPDATE schema_version SET version = 3;
INSERT INTO schema_history VALUES (1, 'run model (start, streams, sample blocks, events, stop); reductions; simulations',
  '2026-12-01T08:00:00.000Z', 'rheo 0.1.0 (git 752c9d8aaaaa)');
INSERT INTO schema_history VALUES (2, 'fits and diagnoses', '2026-12-01T08:00:00.001Z', 'rheo 0.1.0 (git 752c9d8aaaaa)');
INSERT INTO schema_history VALUES (3, 'visits of a reduction', '2026-12-01T08:00:00.002Z', 'rheo 0.1.0 (git 752c9d8aaaaa)');
INSERT INTO runs VALUES (1, 'opalinski-2016', 'a = 1
', 'cb78bd8a17f7b751fe0d4663366dcbc257204033ef7ddd64b1f2969573b5b2e2', 'speeds_rpm = [10]
', 'semolina', 14.25, 'AK', 'rheo 0.1.0 (git 752c9d8aaaaa)', '2026-12-01T09:00:00.000Z', 4242,
  '{"bed_mass_g":180}');
INSERT INTO streams VALUES (1, 1, 0, 'Fn_N', 'N', 'f64', 50.0, '{"gain":2.5}');
INSERT INTO streams VALUES (2, 1, 1, 'phase', '', 'text', 0.0, '{}');
INSERT INTO sample_blocks VALUES (1, 1, 0, 2, X'000000000000F83F00000000000002C0', '2026-12-01T09:00:01.000Z');
INSERT INTO sample_blocks VALUES (2, 2, 0, 1, X'020000007570', '2026-12-01T09:00:01.500Z');
INSERT INTO events VALUES (1, 1, 1, 'note', '{"text":"plate down"}', '2026-12-01T09:00:02.500Z');
INSERT INTO run_stops VALUES (1, 'failed', 'torque limit', '2026-12-01T09:10:00.000Z');
INSERT INTO reductions VALUES (1, '{"window_s":10}', '[{"tau_Pa":1200.0}]', 'rheo 0.1.0 (git 752c9d8bbbbb)',
  '2026-12-01T10:00:00.000Z');
INSERT INTO reduction_inputs VALUES (1, 0, 1, 'logs/a.csv', 'aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa');
INSERT INTO reduction_inputs VALUES (1, 1, NULL, 'logs/b.csv', '');
INSERT INTO visits VALUES (1, 0, 1, 'logs/b.csv', 20.0, 2, 'down', 3, 30.25, 44.75, 37.5, 137.5, 1234.5, 32.875,
  8318.25, 5084.125, 0.6112, 0.00015, '{"leg":"down","temp_c_mean":21.5}');
INSERT INTO simulations VALUES (1, 'dem', '{"disks":4000}', 7, '{"tau_Pa":[1.0,2.0]}', 1,
  'bbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbb', 'rheo 0.1.0 (git 752c9d8cccc)',
  '2026-12-01T11:00:00.000Z');
INSERT INTO fits VALUES (1, 'mu(I)', 1, 1, '{"start":{"mu_s":0.3}}', '{"mu_s":0.38}', 'rheo 0.1.0 (git 752c9d8dddd)',
  '2026-12-01T12:00:00.000Z');
INSERT INTO diagnoses VALUES (1, 1, 1, 1, 1, '{"folds":5}', '{"effect":"none"}', 'rheo 0.1.0 (git 752c9d8eeee)',
  '2026-12-01T13:00:00.000Z');
