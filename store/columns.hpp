#pragma once
// Every column of the run store's record tables, defined once: name, SQL declaration and the
// member of the record struct (store/records.hpp) it holds. schema.cpp builds CREATE TABLE from
// these lists and store.cpp its INSERT and SELECT statements, bindings and reads (store/table.hpp
// says how). The bookkeeping tables schema_version and schema_history stay hand-written in
// schema.cpp, as do indexes and triggers.
//
// To add a column to a table already released (its CREATE TABLE text must not change):
//   1. the member in records.hpp;
//   2. here, one line at the end of the table's columns: column<&Rec::m>("m", "DECL", N), where N
//      is a new schema version (a NOT NULL column needs a non-NULL DEFAULT: ALTER TABLE rule);
//   3. in schema.cpp, the migration {N, "what it adds", ""}: its ALTER TABLE comes from here.
// A member without a column fails the static_assert below its table; test_store_columns round
// trips every member. Lines of released tables are never edited, only appended.
#include "store/records.hpp"
#include "store/table.hpp"

namespace rheo::store::detail {

inline constexpr Column<RunStart> runs_columns[] = {
    key("id", "INTEGER PRIMARY KEY"),
    column<&RunStart::rig>("rig", "TEXT NOT NULL"),
    column<&RunStart::profile_text>("profile_text", "TEXT NOT NULL"),
    column<&RunStart::profile_sha256>("profile_sha256", "TEXT NOT NULL CHECK (length(profile_sha256) = 64)"),
    column<&RunStart::plan_text>("plan_text", "TEXT NOT NULL"),
    column<&RunStart::material>("material", "TEXT NOT NULL"),
    column<&RunStart::moisture_pct>("moisture_pct", "REAL"),
    column<&RunStart::operator_name>("operator", "TEXT NOT NULL"),
    column<&RunStart::software_version>("software_version", "TEXT NOT NULL"),
    column<&RunStart::started_at>("started_at", "TEXT NOT NULL"),
    column<&RunStart::seed>("seed", "INTEGER"),
    column<&RunStart::metadata_json>("metadata_json", "TEXT NOT NULL CHECK (json_valid(metadata_json))"),
};
inline constexpr Table<RunStart> runs_table{"runs", runs_columns};
static_assert(members_read(runs_table) == member_count<RunStart>(), "a RunStart member has no column in runs");

inline constexpr Column<StreamDescriptor> streams_columns[] = {
    key("id", "INTEGER PRIMARY KEY"),
    key("run_id", "INTEGER NOT NULL REFERENCES runs(id)"),
    key("position", "INTEGER NOT NULL"),
    column<&StreamDescriptor::name>("name", "TEXT NOT NULL CHECK (name <> '')"),
    column<&StreamDescriptor::unit>("unit", "TEXT NOT NULL"),
    column<&StreamDescriptor::type>("sample_type", "TEXT NOT NULL CHECK (sample_type IN ('f64', 'i32', 'text'))"),
    column<&StreamDescriptor::rate_hz>("rate_hz", "REAL NOT NULL"),
    column<&StreamDescriptor::calibration_json>("calibration_json",
                                                "TEXT NOT NULL CHECK (json_valid(calibration_json))"),
    constraint("UNIQUE (run_id, name)"),
    constraint("UNIQUE (run_id, position)"),
};
inline constexpr Table<StreamDescriptor> streams_table{"streams", streams_columns};
static_assert(members_read(streams_table) == member_count<StreamDescriptor>(),
              "a StreamDescriptor member has no column in streams");

inline constexpr Column<BlockInfo> sample_blocks_columns[] = {
    assigned_id<&BlockInfo::id>(),
    key("stream_id", "INTEGER NOT NULL REFERENCES streams(id)"),
    column<&BlockInfo::first_sample>("first_sample", "INTEGER NOT NULL CHECK (first_sample >= 0)"),
    column<&BlockInfo::row_count>("row_count", "INTEGER NOT NULL CHECK (row_count > 0)"),
    key("payload", "BLOB NOT NULL"),  // bound without a copy by the append path
    column<&BlockInfo::written_at>("written_at", "TEXT NOT NULL"),
    constraint("UNIQUE (stream_id, first_sample)"),
    computed<&BlockInfo::payload_bytes>("length(payload)"),
};
inline constexpr Table<BlockInfo> sample_blocks_table{"sample_blocks", sample_blocks_columns};
static_assert(members_read(sample_blocks_table) == member_count<BlockInfo>(),
              "a BlockInfo member has no column in sample_blocks");

inline constexpr Column<RunEvent> events_columns[] = {
    assigned_id<&RunEvent::id>(),
    key("run_id", "INTEGER NOT NULL REFERENCES runs(id)"),
    column<&RunEvent::sample_index>("sample_index", "INTEGER NOT NULL"),
    column<&RunEvent::kind>("kind", "TEXT NOT NULL CHECK (kind <> '')"),
    column<&RunEvent::payload_json>("payload_json", "TEXT NOT NULL CHECK (json_valid(payload_json))"),
    column<&RunEvent::recorded_at>("recorded_at", "TEXT NOT NULL"),
};
inline constexpr Table<RunEvent> events_table{"events", events_columns};
static_assert(members_read(events_table) == member_count<RunEvent>(), "a RunEvent member has no column in events");

inline constexpr Column<RunStop> run_stops_columns[] = {
    key("run_id", "INTEGER PRIMARY KEY REFERENCES runs(id)"),
    column<&RunStop::exit_status>("exit_status",
                                  "TEXT NOT NULL CHECK (exit_status IN ('success', 'failed', 'aborted'))"),
    column<&RunStop::reason>("reason", "TEXT NOT NULL"),
    column<&RunStop::stopped_at>("stopped_at", "TEXT NOT NULL"),
};
inline constexpr Table<RunStop> run_stops_table{"run_stops", run_stops_columns};
static_assert(members_read(run_stops_table) == member_count<RunStop>(), "a RunStop member has no column in run_stops");

inline constexpr Column<ReductionRecord> reductions_columns[] = {
    assigned_id<&ReductionRecord::id>(),
    column<&ReductionRecord::parameters_json>("parameters_json", "TEXT NOT NULL CHECK (json_valid(parameters_json))"),
    column<&ReductionRecord::points_json>("points_json", "TEXT NOT NULL CHECK (json_valid(points_json))"),
    column<&ReductionRecord::software_version>("software_version", "TEXT NOT NULL"),
    column<&ReductionRecord::created_at>("created_at", "TEXT NOT NULL"),
};
inline constexpr Table<ReductionRecord> reductions_table{"reductions", reductions_columns};
// + 2: inputs and visits are rows of reduction_inputs and visits.
static_assert(members_read(reductions_table) + 2 == member_count<ReductionRecord>(),
              "a ReductionRecord member has no column in reductions");

inline constexpr Column<InputRef> reduction_inputs_columns[] = {
    key("reduction_id", "INTEGER NOT NULL REFERENCES reductions(id)"),
    key("position", "INTEGER NOT NULL"),
    column<&InputRef::run>("run_id", "INTEGER REFERENCES runs(id)"),
    column<&InputRef::log_source>("log_source", "TEXT NOT NULL"),
    column<&InputRef::log_sha256>("log_sha256", "TEXT NOT NULL"),
    constraint("CHECK (run_id IS NOT NULL OR log_source <> '')"),
    constraint("PRIMARY KEY (reduction_id, position)"),
};
inline constexpr Table<InputRef> reduction_inputs_table{"reduction_inputs", reduction_inputs_columns};
static_assert(members_read(reduction_inputs_table) == member_count<InputRef>(),
              "an InputRef member has no column in reduction_inputs");

inline constexpr Column<SimulationRecord> simulations_columns[] = {
    assigned_id<&SimulationRecord::id>(),
    column<&SimulationRecord::kind>("kind", "TEXT NOT NULL CHECK (kind <> '')"),
    column<&SimulationRecord::parameters_json>("parameters_json", "TEXT NOT NULL CHECK (json_valid(parameters_json))"),
    column<&SimulationRecord::seed>("seed", "INTEGER"),
    column<&SimulationRecord::result_json>("result_json", "TEXT NOT NULL CHECK (json_valid(result_json))"),
    column<&SimulationRecord::run>("run_id", "INTEGER REFERENCES runs(id)"),
    column<&SimulationRecord::profile_sha256>("profile_sha256", "TEXT NOT NULL"),
    column<&SimulationRecord::software_version>("software_version", "TEXT NOT NULL"),
    column<&SimulationRecord::created_at>("created_at", "TEXT NOT NULL"),
};
inline constexpr Table<SimulationRecord> simulations_table{"simulations", simulations_columns};
static_assert(members_read(simulations_table) == member_count<SimulationRecord>(),
              "a SimulationRecord member has no column in simulations");

inline constexpr Column<FitRecord> fits_columns[] = {
    assigned_id<&FitRecord::id>(),
    column<&FitRecord::model>("model", "TEXT NOT NULL CHECK (model <> '')"),
    column<&FitRecord::reduction>("reduction_id", "INTEGER REFERENCES reductions(id)"),
    column<&FitRecord::simulation>("simulation_id", "INTEGER REFERENCES simulations(id)"),
    column<&FitRecord::parameters_json>("parameters_json", "TEXT NOT NULL CHECK (json_valid(parameters_json))"),
    column<&FitRecord::result_json>("result_json", "TEXT NOT NULL CHECK (json_valid(result_json))"),
    column<&FitRecord::software_version>("software_version", "TEXT NOT NULL"),
    column<&FitRecord::created_at>("created_at", "TEXT NOT NULL"),
};
inline constexpr Table<FitRecord> fits_table{"fits", fits_columns};
static_assert(members_read(fits_table) == member_count<FitRecord>(), "a FitRecord member has no column in fits");

inline constexpr Column<DiagnosisRecord> diagnoses_columns[] = {
    assigned_id<&DiagnosisRecord::id>(),
    column<&DiagnosisRecord::run>("run_id", "INTEGER REFERENCES runs(id)"),
    column<&DiagnosisRecord::reduction>("reduction_id", "INTEGER REFERENCES reductions(id)"),
    column<&DiagnosisRecord::simulation>("simulation_id", "INTEGER REFERENCES simulations(id)"),
    column<&DiagnosisRecord::baseline_fit>("baseline_fit_id", "INTEGER REFERENCES fits(id)"),
    column<&DiagnosisRecord::parameters_json>("parameters_json", "TEXT NOT NULL CHECK (json_valid(parameters_json))"),
    column<&DiagnosisRecord::report_json>("report_json", "TEXT NOT NULL CHECK (json_valid(report_json))"),
    column<&DiagnosisRecord::software_version>("software_version", "TEXT NOT NULL"),
    column<&DiagnosisRecord::created_at>("created_at", "TEXT NOT NULL"),
};
inline constexpr Table<DiagnosisRecord> diagnoses_table{"diagnoses", diagnoses_columns};
static_assert(members_read(diagnoses_table) == member_count<DiagnosisRecord>(),
              "a DiagnosisRecord member has no column in diagnoses");

inline constexpr Column<VisitRecord> visits_columns[] = {
    key("reduction_id", "INTEGER NOT NULL REFERENCES reductions(id)"),
    key("position", "INTEGER NOT NULL CHECK (position >= 0)"),
    column<&VisitRecord::log_index>("log_index", "INTEGER NOT NULL CHECK (log_index >= 0)"),
    column<&VisitRecord::log_source>("log_source", "TEXT NOT NULL"),
    column<&VisitRecord::setpoint_rpm>("setpoint_rpm", "REAL NOT NULL"),
    column<&VisitRecord::rep>("rep", "INTEGER NOT NULL"),
    column<&VisitRecord::leg>("leg", "TEXT NOT NULL CHECK (leg IN ('up', 'down', 'single'))"),
    column<&VisitRecord::visit_in_leg>("visit_in_leg", "INTEGER NOT NULL CHECK (visit_in_leg >= 0)"),
    column<&VisitRecord::t_begin_s>("t_begin_s", "REAL NOT NULL"),
    column<&VisitRecord::t_end_s>("t_end_s", "REAL NOT NULL CHECK (t_end_s >= t_begin_s)"),
    column<&VisitRecord::t_mid_s>("t_mid_s", "REAL NOT NULL"),
    column<&VisitRecord::elapsed_s>("elapsed_s", "REAL NOT NULL"),
    column<&VisitRecord::strain>("strain", "REAL NOT NULL"),
    column<&VisitRecord::gamma_dot_per_s>("gamma_dot_per_s", "REAL NOT NULL"),
    column<&VisitRecord::sigma_Pa>("sigma_Pa", "REAL NOT NULL"),
    column<&VisitRecord::tau_Pa>("tau_Pa", "REAL NOT NULL"),
    column<&VisitRecord::ratio>("ratio", "REAL"),
    column<&VisitRecord::ratio_se>("ratio_se", "REAL"),
    column<&VisitRecord::row_json>("row_json", "TEXT NOT NULL CHECK (json_valid(row_json))"),
    constraint("PRIMARY KEY (reduction_id, position)"),
};
inline constexpr Table<VisitRecord> visits_table{"visits", visits_columns};
static_assert(members_read(visits_table) == member_count<VisitRecord>(),
              "a VisitRecord member has no column in visits");

// Every record table, for what is done to all of them (the columns a migration adds).
template <typename F>
void for_each_table(F&& f) {
  f(runs_table);
  f(streams_table);
  f(sample_blocks_table);
  f(events_table);
  f(run_stops_table);
  f(reductions_table);
  f(reduction_inputs_table);
  f(simulations_table);
  f(fits_table);
  f(diagnoses_table);
  f(visits_table);
}

}  // namespace rheo::store::detail
