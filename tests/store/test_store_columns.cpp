// Every column of every record table, checked two ways: a record with a distinct, non-default
// value in every member comes back equal (a member bound to the wrong column, or not at all,
// fails), and a store written before the column lists moved into store/columns.hpp still has the
// same schema text and reads back field by field.
#include <SQLiteCpp/SQLiteCpp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/sha256.hpp"
#include "store/store.hpp"
#include "tests/store/temp_dir.hpp"

using namespace rheo::store;
using rheo::test::TempDir;

namespace {

// The schema as sqlite keeps it: one row per table, index and trigger, in the order made.
struct SchemaRow {
  std::string type, name, table, sql;
  std::int64_t rootpage = 0;
  bool operator==(const SchemaRow&) const = default;
};

std::vector<SchemaRow> schema_of(const std::filesystem::path& file) {
  SQLite::Database db(file.string(), SQLite::OPEN_READONLY);
  SQLite::Statement q(db, "SELECT type, name, tbl_name, coalesce(sql, ''), rootpage FROM sqlite_schema ORDER BY rowid");
  std::vector<SchemaRow> rows;
  while (q.executeStep()) {
    rows.push_back({q.getColumn(0).getString(), q.getColumn(1).getString(), q.getColumn(2).getString(),
                    q.getColumn(3).getString(), q.getColumn(4).getInt64()});
  }
  return rows;
}

// store-v3.sql: the DDL of schema versions 1 to 3 as rheo wrote it before the column lists moved,
// and a row in every record table.
void make_v3_store(const std::filesystem::path& file) {
  std::ifstream in(std::string(RHEO_SOURCE_DIR) + "/tests/store/data/store-v3.sql");
  REQUIRE(in);
  std::stringstream sql;
  sql << in.rdbuf();
  SQLite::Database db(file.string(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
  db.exec(sql.str());
}

std::string sha_of(char c) { return std::string(64, c); }

}  // namespace

TEST_CASE("a new store has exactly the schema text of the stores rheo already wrote", "[store]") {
  TempDir dir;
  const auto old_file = dir.path / "old.sqlite";
  const auto new_file = dir.path / "new.sqlite";
  make_v3_store(old_file);
  { auto store = Store::open(new_file); }
  const auto old_schema = schema_of(old_file);
  const auto new_schema = schema_of(new_file);
  REQUIRE(old_schema.size() == new_schema.size());
  for (std::size_t i = 0; i < old_schema.size(); ++i) {
    INFO(old_schema[i].type << " " << old_schema[i].name);
    CHECK(new_schema[i].name == old_schema[i].name);
    CHECK(new_schema[i].sql == old_schema[i].sql);
    CHECK(new_schema[i] == old_schema[i]);
  }
  // Not vacuous: every record table is in it.
  for (const char* table : {"runs", "streams", "sample_blocks", "events", "run_stops", "reductions", "reduction_inputs",
                            "visits", "simulations", "fits", "diagnoses"}) {
    INFO(table);
    CHECK(std::count_if(new_schema.begin(), new_schema.end(),
                        [&](const SchemaRow& r) { return r.type == "table" && r.name == table; }) == 1);
  }
}

TEST_CASE("a version-3 store written before the column lists moved reads back every field", "[store]") {
  TempDir dir;
  const auto file = dir.path / "v3.sqlite";
  make_v3_store(file);
  auto store = Store::open(file, {.must_exist = true});
  CHECK(store.schema_version() == 3);

  const RunStart start{.rig = "opalinski-2016",
                       .profile_text = "a = 1\n",
                       .profile_sha256 = "cb78bd8a17f7b751fe0d4663366dcbc257204033ef7ddd64b1f2969573b5b2e2",
                       .plan_text = "speeds_rpm = [10]\n",
                       .material = "semolina",
                       .moisture_pct = 14.25,
                       .operator_name = "AK",
                       .software_version = "rheo 0.1.0 (git 752c9d8aaaaa)",
                       .started_at = "2026-12-01T09:00:00.000Z",
                       .seed = 4242,
                       .metadata_json = R"({"bed_mass_g":180})"};
  CHECK(store.run_start(1) == start);
  CHECK(rheo::sha256_hex(start.profile_text) == start.profile_sha256);  // the fixture is self-consistent

  const auto streams = store.streams(1);
  REQUIRE(streams.size() == 2);
  CHECK(streams[0] == Stream{.id = 1,
                             .run = 1,
                             .position = 0,
                             .descriptor = {"Fn_N", "N", SampleType::f64, 50.0, R"({"gain":2.5})"},
                             .sample_count = 2});
  CHECK(streams[1] == Stream{.id = 2,
                             .run = 1,
                             .position = 1,
                             .descriptor = {"phase", "", SampleType::text, 0.0, "{}"},
                             .sample_count = 1});
  CHECK(store.read_f64(1) == std::vector<double>{1.5, -2.25});
  CHECK(store.read_text(2) == std::vector<std::string>{"up"});
  CHECK(store.blocks(2) == std::vector<BlockInfo>{{2, 0, 1, 6, "2026-12-01T09:00:01.500Z"}});
  CHECK(store.events(1) ==
        std::vector<RunEvent>{{1, 1, "note", R"({"text":"plate down"})", "2026-12-01T09:00:02.500Z"}});
  CHECK(store.run_stop(1) == RunStop{ExitStatus::failed, "torque limit", "2026-12-01T09:10:00.000Z"});

  const ReductionRecord reduction{.id = 1,
                                  .inputs = {{1, "logs/a.csv", sha_of('a')}, {std::nullopt, "logs/b.csv", ""}},
                                  .parameters_json = R"({"window_s":10})",
                                  .points_json = R"([{"tau_Pa":1200.0}])",
                                  .visits = {{.log_index = 1,
                                              .log_source = "logs/b.csv",
                                              .setpoint_rpm = 20.0,
                                              .rep = 2,
                                              .leg = "down",
                                              .visit_in_leg = 3,
                                              .t_begin_s = 30.25,
                                              .t_end_s = 44.75,
                                              .t_mid_s = 37.5,
                                              .elapsed_s = 137.5,
                                              .strain = 1234.5,
                                              .gamma_dot_per_s = 32.875,
                                              .sigma_Pa = 8318.25,
                                              .tau_Pa = 5084.125,
                                              .ratio = 0.6112,
                                              .ratio_se = 0.00015,
                                              .row_json = R"({"leg":"down","temp_c_mean":21.5})"}},
                                  .software_version = "rheo 0.1.0 (git 752c9d8bbbbb)",
                                  .created_at = "2026-12-01T10:00:00.000Z"};
  CHECK(store.reduction(1) == reduction);
  CHECK(store.simulation(1) == SimulationRecord{.id = 1,
                                                .kind = "dem",
                                                .parameters_json = R"({"disks":4000})",
                                                .seed = 7,
                                                .result_json = R"({"tau_Pa":[1.0,2.0]})",
                                                .run = 1,
                                                .profile_sha256 = sha_of('b'),
                                                .software_version = "rheo 0.1.0 (git 752c9d8cccc)",
                                                .created_at = "2026-12-01T11:00:00.000Z"});
  CHECK(store.fit(1) == FitRecord{.id = 1,
                                  .model = "mu(I)",
                                  .reduction = 1,
                                  .simulation = 1,
                                  .parameters_json = R"({"start":{"mu_s":0.3}})",
                                  .result_json = R"({"mu_s":0.38})",
                                  .software_version = "rheo 0.1.0 (git 752c9d8dddd)",
                                  .created_at = "2026-12-01T12:00:00.000Z"});
  CHECK(store.diagnosis(1) == DiagnosisRecord{.id = 1,
                                              .run = 1,
                                              .reduction = 1,
                                              .simulation = 1,
                                              .baseline_fit = 1,
                                              .parameters_json = R"({"folds":5})",
                                              .report_json = R"({"effect":"none"})",
                                              .software_version = "rheo 0.1.0 (git 752c9d8eeee)",
                                              .created_at = "2026-12-01T13:00:00.000Z"});
  // And it still takes new records after the old ones.
  const RunId second = store.begin_run({.rig = "new-rig"});
  CHECK(second == 2);
  CHECK(store.run_start(second).rig == "new-rig");
}

TEST_CASE("every member of every record survives a round trip through the store", "[store]") {
  // Distinct values in every member, none the member's default, and ids of different tables
  // that differ, so that two columns swapped, or a member with no column, read back unequal.
  TempDir dir;
  const auto file = dir.path / "runs.sqlite";
  RunStart start{.rig = "rig-rt",
                 .profile_text = "[rig]\nname = \"rt\"\n",
                 .profile_sha256 = rheo::sha256_hex("[rig]\nname = \"rt\"\n"),
                 .plan_text = "speeds_rpm = [5]\n",
                 .material = "glass beads",
                 .moisture_pct = 3.75,
                 .operator_name = "JD",
                 .software_version = "rheo 9.9.1 (git round-trip)",
                 .started_at = "2026-12-16T01:02:03.004Z",
                 .seed = 987654321012,
                 .metadata_json = R"({"bed_mass_g":95})"};
  const StreamDescriptor torque{"torque_Nm", "N m", SampleType::i32, 12.5, R"({"offset":3})"};
  const RunEvent event{0, 17, "speed_set", R"({"rpm":20})", "2026-12-16T01:02:04.005Z"};
  const RunStop stop{ExitStatus::aborted, "operator stop", "2026-12-16T01:02:05.006Z"};
  const VisitRecord visit{.log_index = 1,
                          .log_source = "logs/x.csv",
                          .setpoint_rpm = 30.5,
                          .rep = 2,
                          .leg = "down",
                          .visit_in_leg = 4,
                          .t_begin_s = 10.25,
                          .t_end_s = 20.5,
                          .t_mid_s = 15.375,
                          .elapsed_s = 115.375,
                          .strain = 2.125,
                          .gamma_dot_per_s = 3.0625,
                          .sigma_Pa = 4000.5,
                          .tau_Pa = 2500.25,
                          .ratio = 0.625,
                          .ratio_se = 0.0125,
                          .row_json = R"({"leg":"down","rep":2})"};

  RunId run = 0;
  StreamId stream = 0;
  ReductionRecord reduction;
  SimulationRecord simulation;
  FitRecord fit;
  DiagnosisRecord diagnosis;
  {
    auto store = Store::open(file);
    const RunId other_run = store.begin_run({.rig = "other"});
    const StreamId other_stream = store.add_stream(other_run, {"Fn_N", "N", SampleType::f64, 50, "{}"});
    store.append_block(other_stream, 0, std::vector<double>{0.5});
    store.append_block(other_stream, 1, std::vector<double>{0.25});
    run = store.begin_run(start);
    store.add_stream(run, {"t_s", "s", SampleType::f64, 50, "{}"});
    stream = store.add_stream(run, torque);
    store.append_block(stream, 0, std::vector<std::int32_t>{1, -2, 3});
    store.append_block(stream, 3, std::vector<std::int32_t>{4, 5});
    store.add_event(run, event);
    store.add_event(run, {0, 3, "note", "{}", "2026-12-16T01:02:04.000Z"});
    store.end_run(run, stop);

    const InputRef unused{other_run, "", ""};
    for (int i = 0; i < 2; ++i) store.add_reduction({.inputs = {unused}});
    reduction = {.inputs = {{run, "logs/x.csv", sha_of('c')}, {std::nullopt, "logs/y.csv", sha_of('d')}},
                 .parameters_json = R"({"window_s":12})",
                 .points_json = R"([{"tau_Pa":2500.25}])",
                 .visits = {visit},
                 .software_version = "rheo 9.9.2 (git round-trip)",
                 .created_at = "2026-12-16T01:02:06.007Z"};
    reduction.id = store.add_reduction(reduction);

    for (int i = 0; i < 3; ++i) store.add_simulation({.kind = "unused"});
    simulation = {.kind = "bed_model",
                  .parameters_json = R"({"disks":300})",
                  .seed = 11,
                  .result_json = R"({"tau_Pa":[3.5]})",
                  .run = run,
                  .profile_sha256 = sha_of('e'),
                  .software_version = "rheo 9.9.3 (git round-trip)",
                  .created_at = "2026-12-16T01:02:07.008Z"};
    simulation.id = store.add_simulation(simulation);

    for (int i = 0; i < 4; ++i) store.add_fit({.model = "unused"});
    fit = {.model = "mu(I)",
           .reduction = reduction.id,
           .simulation = simulation.id,
           .parameters_json = R"({"start":{"mu_s":0.2}})",
           .result_json = R"({"mu_s":0.41})",
           .software_version = "rheo 9.9.4 (git round-trip)",
           .created_at = "2026-12-16T01:02:08.009Z"};
    fit.id = store.add_fit(fit);

    for (int i = 0; i < 5; ++i) store.add_diagnosis({});
    diagnosis = {.run = run,
                 .reduction = reduction.id,
                 .simulation = simulation.id,
                 .baseline_fit = fit.id,
                 .parameters_json = R"({"folds":4})",
                 .report_json = R"({"effect":"capillary_cohesion"})",
                 .software_version = "rheo 9.9.5 (git round-trip)",
                 .created_at = "2026-12-16T01:02:09.010Z"};
    diagnosis.id = store.add_diagnosis(diagnosis);
  }
  // The ids differ from each other, so a foreign key read from the wrong column shows.
  REQUIRE(run == 2);
  REQUIRE(stream == 3);
  REQUIRE(reduction.id == 3);
  REQUIRE(simulation.id == 4);
  REQUIRE(fit.id == 5);
  REQUIRE(diagnosis.id == 6);

  auto store = Store::open(file);  // from the file, not from a cache
  CHECK(store.run_start(run) == start);
  const auto streams = store.streams(run);
  REQUIRE(streams.size() == 2);
  CHECK(streams[1] == Stream{.id = stream, .run = run, .position = 1, .descriptor = torque, .sample_count = 5});
  const auto blocks = store.blocks(stream);
  REQUIRE(blocks.size() == 2);
  CHECK(blocks[1].first_sample == 3);
  CHECK(blocks[1].row_count == 2);
  CHECK(blocks[1].payload_bytes == 8);
  CHECK(blocks[1].written_at.size() == 24);
  CHECK(blocks[1].id == 4);  // blocks 1 and 2 are the other run's
  CHECK(store.read_i32(stream) == std::vector<std::int32_t>{1, -2, 3, 4, 5});
  const auto events = store.events(run);
  REQUIRE(events.size() == 2);
  CHECK(events[0] == RunEvent{2, 3, "note", "{}", "2026-12-16T01:02:04.000Z"});
  RunEvent expected_event = event;
  expected_event.id = 1;
  CHECK(events[1] == expected_event);
  CHECK(store.run_stop(run) == stop);
  CHECK(store.reduction(reduction.id) == reduction);
  CHECK(store.simulation(simulation.id) == simulation);
  CHECK(store.fit(fit.id) == fit);
  CHECK(store.diagnosis(diagnosis.id) == diagnosis);
}
