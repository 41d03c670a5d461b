#include <SQLiteCpp/SQLiteCpp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/sha256.hpp"
#include "core/version.hpp"
#include "store/store.hpp"
#include "tests/store/temp_dir.hpp"

using namespace rheo::store;
using rheo::test::TempDir;

namespace {

RunStart semolina_start() {
  RunStart s;
  s.rig = "opalinski-2016";
  s.profile_text = "[rig]\nname = \"test\"\n";
  s.plan_text = "speeds_rpm = [10, 20]\n";
  s.material = "semolina";
  s.moisture_pct = 14.2;
  s.operator_name = "AK";
  s.seed = 42;
  s.metadata_json = R"({"bed_mass_g": 180})";
  return s;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

// Tampering goes through a plain SQLite connection, as any outside tool would.
void exec_raw(const std::filesystem::path& db_file, const std::string& sql) {
  SQLite::Database db(db_file.string(), SQLite::OPEN_READWRITE);
  db.exec(sql);
}

}  // namespace

TEST_CASE("a run's start, streams, blocks, events and stop read back as written", "[store]") {
  TempDir dir;
  const auto file = dir.path / "runs.sqlite";
  RunId run = 0;
  StreamId fn = 0, rep = 0, phase = 0;
  {
    auto store = Store::open(file);
    CHECK(store.schema_version() == 3);
    run = store.begin_run(semolina_start());
    fn = store.add_stream(run, {"Fn_N", "N", SampleType::f64, 50, R"({"sensitivity_mV_per_V": 2.0})"});
    rep = store.add_stream(run, {"rep", "", SampleType::i32, 50, "{}"});
    phase = store.add_stream(run, {"phase", "", SampleType::text, 50, "{}"});
    Store::Transaction tx(store);
    const std::vector<double> a{0.1, -0.0, 1e-300}, b{12345.678};
    store.append_block(fn, 0, a);
    store.append_block(fn, 3, b);
    const std::vector<std::int32_t> reps{1, 1, -7, 2147483647};
    store.append_block(rep, 0, reps);
    const std::vector<std::string> phases{"work", "", "tare, lifted"};
    store.append_block(phase, 0, phases);
    store.add_event(run, {0, 2, "speed_set", R"({"setpoint_rpm": 20})", ""});
    store.add_event(run, {0, 1, "phase", R"({"phase": "work"})", ""});
    tx.commit();
    store.end_run(run, {ExitStatus::success, "plan complete", ""});
  }
  auto store = Store::open(file, {.sync_full = true, .must_exist = true});
  const auto start = store.run_start(run);
  CHECK(start.rig == "opalinski-2016");
  CHECK(start.profile_sha256 == rheo::sha256_hex("[rig]\nname = \"test\"\n"));
  CHECK(start.plan_text == "speeds_rpm = [10, 20]\n");
  CHECK(start.moisture_pct == 14.2);
  CHECK(start.seed == 42);
  CHECK(start.software_version == rheo::software_version());
  CHECK(start.started_at.size() == 24);  // 2026-12-13T01:33:15.123Z
  CHECK(start.metadata_json == R"({"bed_mass_g": 180})");

  const auto fn_values = store.read_f64(fn);
  REQUIRE(fn_values.size() == 4);
  CHECK(fn_values[0] == 0.1);
  CHECK(std::bit_cast<std::uint64_t>(fn_values[1]) == std::bit_cast<std::uint64_t>(-0.0));
  CHECK(fn_values[2] == 1e-300);
  CHECK(fn_values[3] == 12345.678);
  CHECK(store.read_i32(rep) == std::vector<std::int32_t>{1, 1, -7, 2147483647});
  CHECK(store.read_text(phase) == std::vector<std::string>{"work", "", "tare, lifted"});

  const auto blocks = store.blocks(fn);
  REQUIRE(blocks.size() == 2);
  CHECK(blocks[1].first_sample == 3);
  CHECK(blocks[1].row_count == 1);
  CHECK(blocks[1].payload_bytes == 8);

  const auto streams = store.streams(run);
  REQUIRE(streams.size() == 3);
  CHECK(streams[0].descriptor.name == "Fn_N");
  CHECK(streams[0].descriptor.calibration_json == R"({"sensitivity_mV_per_V": 2.0})");
  CHECK(streams[0].sample_count == 4);
  CHECK(streams[2].position == 2);
  CHECK(streams[2].descriptor.type == SampleType::text);

  const auto events = store.events(run);
  REQUIRE(events.size() == 2);
  CHECK(events[0].kind == "phase");  // ordered by sample index
  CHECK(events[1].sample_index == 2);

  const auto runs = store.list_runs();
  REQUIRE(runs.size() == 1);
  CHECK(runs[0].material == "semolina");
  CHECK(runs[0].stream_count == 3);
  CHECK(runs[0].sample_count == 4);
  REQUIRE(runs[0].stop.has_value());
  CHECK(runs[0].stop->exit_status == ExitStatus::success);
  CHECK(runs[0].stop->reason == "plan complete");
}

TEST_CASE("raw data cannot be changed or deleted, not even with plain SQL", "[store]") {
  TempDir dir;
  const auto file = dir.path / "runs.sqlite";
  {
    auto store = Store::open(file);
    const RunId run = store.begin_run(semolina_start());
    const StreamId fn = store.add_stream(run, {"Fn_N", "N", SampleType::f64, 50, "{}"});
    const std::vector<double> v{1.0, 2.0};
    store.append_block(fn, 0, v);
    store.add_event(run, {0, 0, "note", "{}", ""});
    store.end_run(run, {ExitStatus::failed, "drive fault", ""});
  }
  for (const char* sql : {"UPDATE sample_blocks SET payload = X'00'", "DELETE FROM sample_blocks",
                          "UPDATE runs SET material = 'flour'", "DELETE FROM runs", "UPDATE streams SET unit = 'kN'",
                          "DELETE FROM events", "UPDATE run_stops SET exit_status = 'success'"}) {
    INFO(sql);
    CHECK_THAT(message_of([&] { exec_raw(file, sql); }), Catch::Contains("raw data is immutable"));
  }
  auto store = Store::open(file);
  CHECK(store.read_f64(1) == std::vector<double>{1.0, 2.0});
  CHECK(store.run_stop(1)->exit_status == ExitStatus::failed);
}

TEST_CASE("a block must continue its stream, match its type, and precede the stop record", "[store]") {
  TempDir dir;
  auto store = Store::open(dir.path / "runs.sqlite");
  const RunId run = store.begin_run(semolina_start());
  const StreamId fn = store.add_stream(run, {"Fn_N", "N", SampleType::f64, 50, "{}"});
  const std::vector<double> v{1.0, 2.0};
  store.append_block(fn, 0, v);
  CHECK_THAT(message_of([&] { store.append_block(fn, 5, v); }),
             Catch::Contains("cannot append block at sample 5") && Catch::Contains("does not continue its stream"));
  CHECK_THAT(message_of([&] { store.append_block(fn, 0, v); }), Catch::Contains("does not continue its stream"));
  const std::vector<std::int32_t> ints{1};
  CHECK_THAT(message_of([&] { store.append_block(fn, 2, ints); }), Catch::Contains("holds f64 samples, not i32"));
  CHECK_THAT(message_of([&] { store.append_block(fn, 2, std::span<const double>{}); }),
             Catch::Contains("at least one row"));
  CHECK_THAT(message_of([&] {
               store.add_stream(run, {"Fn_N", "N", SampleType::f64, 50, "{}"});
             }),
             Catch::Contains("cannot add stream 'Fn_N'"));
  store.end_run(run, {ExitStatus::success, "", ""});
  CHECK_THAT(message_of([&] { store.append_block(fn, 2, v); }), Catch::Contains("no more sample blocks"));
  CHECK_THAT(message_of([&] { store.add_event(run, {0, 2, "note", "{}", ""}); }), Catch::Contains("no more events"));
  CHECK_THAT(message_of([&] {
               store.end_run(run, {ExitStatus::failed, "", ""});
             }),
             Catch::Contains("cannot record the stop"));
  CHECK(store.read_f64(fn) == std::vector<double>{1.0, 2.0});
}

TEST_CASE("start records are checked: JSON, rig, profile hash", "[store]") {
  TempDir dir;
  auto store = Store::open(dir.path / "runs.sqlite");
  auto bad_json = semolina_start();
  bad_json.metadata_json = "{bed_mass_g: 180}";
  CHECK_THAT(message_of([&] { store.begin_run(bad_json); }),
             Catch::Contains("metadata_json: expected a JSON document, got '{bed_mass_g: 180}'"));
  auto bad_hash = semolina_start();
  bad_hash.profile_sha256 = std::string(64, '0');
  CHECK_THAT(message_of([&] { store.begin_run(bad_hash); }), Catch::Contains("not the SHA-256 of profile_text"));
  auto no_rig = semolina_start();
  no_rig.rig.clear();
  CHECK_THAT(message_of([&] { store.begin_run(no_rig); }), Catch::Contains("needs a rig id"));
  CHECK(store.list_runs().empty());
}

TEST_CASE("an uncommitted transaction is rolled back, a committed one stays", "[store]") {
  TempDir dir;
  const auto file = dir.path / "runs.sqlite";
  auto store = Store::open(file);
  const RunId run = store.begin_run(semolina_start());
  const StreamId fn = store.add_stream(run, {"Fn_N", "N", SampleType::f64, 50, "{}"});
  const std::vector<double> first{1.0}, second{2.0};
  {
    Store::Transaction tx(store);
    store.append_block(fn, 0, first);
    tx.commit();
  }
  {
    Store::Transaction tx(store);
    store.append_block(fn, 1, second);
  }
  CHECK(store.read_f64(fn) == std::vector<double>{1.0});
  store.append_block(fn, 1, second);  // the stream continues where the committed data ends
  CHECK(store.read_f64(fn) == std::vector<double>{1.0, 2.0});
  {
    Store::Transaction tx(store);
    Store moved = std::move(store);  // a transaction follows the store's state, not the handle
    const std::vector<double> third{3.0};
    moved.append_block(fn, 2, third);
    tx.commit();
    CHECK(moved.read_f64(fn) == std::vector<double>{1.0, 2.0, 3.0});
    CHECK_THROWS_WITH(tx.commit(), Catch::Contains("transaction already committed"));
  }
}

TEST_CASE("kill -9 mid-run loses nothing committed, recovery marks the run aborted", "[store]") {
  TempDir dir;
  const auto file = dir.path / "runs.sqlite";
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // The run engine: one committed block per second of data, then killed inside the next one.
    auto store = Store::open(file);
    const RunId run = store.begin_run(semolina_start());
    const StreamId fn = store.add_stream(run, {"Fn_N", "N", SampleType::f64, 50, "{}"});
    std::vector<double> second(50);
    for (int s = 0; s < 3; ++s) {
      for (int i = 0; i < 50; ++i) second[static_cast<std::size_t>(i)] = s * 50 + i;
      Store::Transaction tx(store);
      store.append_block(fn, s * 50, second);
      tx.commit();
    }
    Store::Transaction tx(store);
    store.append_block(fn, 150, second);
    raise(SIGKILL);
  }
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(WTERMSIG(status) == SIGKILL);

  auto store = Store::open(file);
  const auto runs = store.list_runs();
  REQUIRE(runs.size() == 1);
  CHECK_FALSE(runs[0].stop.has_value());
  const auto values = store.read_f64(store.streams(runs[0].id)[0].id);
  REQUIRE(values.size() == 150);
  CHECK(values[0] == 0.0);
  CHECK(values[149] == 149.0);
  CHECK(store.mark_unfinished_runs_aborted() == std::vector<RunId>{runs[0].id});
  const auto stop = store.run_stop(runs[0].id);
  REQUIRE(stop.has_value());
  CHECK(stop->exit_status == ExitStatus::aborted);
  CHECK(stop->reason == "no stop record when the store was opened");
  CHECK(store.mark_unfinished_runs_aborted().empty());
}

TEST_CASE("derived records keep their provenance", "[store]") {
  TempDir dir;
  auto store = Store::open(dir.path / "runs.sqlite");
  const RunId run = store.begin_run(semolina_start());
  store.end_run(run, {ExitStatus::success, "", ""});

  ReductionRecord r;
  r.inputs = {InputRef{run, "", ""}, InputRef{std::nullopt, "logs/semolina-16pct.csv", std::string(64, 'a')}};
  r.parameters_json = R"({"window_s": 10})";
  r.points_json = R"([{"setpoint_rpm": 20, "tau_Pa": 1520.5}])";
  const ReductionId rid = store.add_reduction(r);
  const auto back = store.reduction(rid);
  REQUIRE(back.inputs.size() == 2);
  CHECK(back.inputs[0].run == run);
  CHECK(back.inputs[1].log_source == "logs/semolina-16pct.csv");
  CHECK(back.points_json == r.points_json);
  CHECK(back.software_version == rheo::software_version());
  CHECK(store.reductions_of_run(run) == std::vector<ReductionId>{rid});

  SimulationRecord s{.kind = "dem",
                     .parameters_json = R"({"disks": 4000})",
                     .seed = 7,
                     .result_json = R"({"tau_Pa": [1.0, 2.0]})",
                     .run = run};
  const SimulationId sid = store.add_simulation(s);
  CHECK(store.simulation(sid).seed == 7);
  CHECK(store.simulation(sid).run == run);
  CHECK(store.simulation(sid).result_json == R"({"tau_Pa": [1.0, 2.0]})");
  CHECK(store.list_simulations() == std::vector<SimulationId>{sid});

  FitRecord f{.model = "mu(I)", .reduction = rid, .simulation = sid, .result_json = R"({"mu_s": 0.38})"};
  const FitId fid = store.add_fit(f);
  CHECK(store.fit(fid).reduction == rid);
  CHECK(store.fit(fid).result_json == R"({"mu_s": 0.38})");
  DiagnosisRecord d{
      .run = run, .reduction = rid, .simulation = sid, .baseline_fit = fid, .report_json = R"({"effect": "none"})"};
  CHECK(store.diagnosis(store.add_diagnosis(d)).baseline_fit == fid);

  CHECK_THAT(message_of([&] { store.add_reduction(ReductionRecord{}); }), Catch::Contains("at least one input"));
  CHECK(back.visits.empty());
  CHECK_THAT(message_of([&] { store.add_simulation({.kind = "dem", .result_json = "[1,"}); }),
             Catch::Contains("result_json: expected a JSON document"));
  SimulationRecord orphan{.kind = "dem", .run = 999};
  CHECK_THAT(message_of([&] { store.add_simulation(orphan); }), Catch::Contains("FOREIGN KEY"));
}

TEST_CASE("a version-1 store is migrated to the current schema with its data intact", "[store]") {
  TempDir dir;
  const auto file = dir.path / "old.sqlite";
  {
    std::ifstream in(std::string(RHEO_SOURCE_DIR) + "/tests/store/data/store-v1.sql");
    REQUIRE(in);
    std::stringstream sql;
    sql << in.rdbuf();
    SQLite::Database db(file.string(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    db.exec(sql.str());
  }
  auto store = Store::open(file);
  CHECK(store.schema_version() == 3);
  const auto runs = store.list_runs();
  REQUIRE(runs.size() == 1);
  CHECK(runs[0].material == "semolina");
  CHECK(runs[0].moisture_pct == 12.5);
  CHECK(store.run_start(1).profile_sha256 == rheo::sha256_hex("a = 1\n"));
  CHECK(store.read_f64(1) == std::vector<double>{1.5, -2.25});
  CHECK(store.events(1).at(0).payload_json == R"({"text":"plate down"})");
  CHECK(store.reduction(1).inputs.at(0).run == 1);
  // Tables of versions 2 and 3 now exist and work; the old reduction has no visits.
  const FitId fid = store.add_fit({.model = "linear", .reduction = 1});
  CHECK(store.fit(fid).model == "linear");
  CHECK(store.reduction(1).visits.empty());
  {
    SQLite::Database db(file.string(), SQLite::OPEN_READONLY);
    SQLite::Statement q(db, "SELECT version, software_version FROM schema_history ORDER BY version");
    REQUIRE(q.executeStep());
    CHECK(q.getColumn(0).getInt() == 1);
    CHECK(q.getColumn(1).getString() == "rheo 0.0.9 (git 000000000000)");
    REQUIRE(q.executeStep());
    CHECK(q.getColumn(0).getInt() == 2);
    CHECK(q.getColumn(1).getString() == rheo::software_version());
    REQUIRE(q.executeStep());
    CHECK(q.getColumn(0).getInt() == 3);
    CHECK_FALSE(q.executeStep());
  }
  // The raw data of the old run is still protected.
  CHECK_THAT(message_of([&] { exec_raw(file, "DELETE FROM sample_blocks"); }),
             Catch::Contains("raw data is immutable"));
}

TEST_CASE("a store from a newer rheo, a foreign database and a missing file are refused by name", "[store]") {
  TempDir dir;
  const auto newer = dir.path / "newer.sqlite";
  { auto store = Store::open(newer); }
  exec_raw(newer, "UPDATE schema_version SET version = 99");
  CHECK_THAT(message_of([&] { Store::open(newer); }),
             Catch::Contains(newer.string() + ": written by a newer rheo (schema version 99)"));

  const auto foreign = dir.path / "foreign.sqlite";
  {
    SQLite::Database db(foreign.string(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    db.exec("CREATE TABLE t (x)");
  }
  CHECK_THAT(message_of([&] { Store::open(foreign); }), Catch::Contains("not a rheo store"));

  const auto text = dir.path / "notes.txt";
  std::ofstream(text) << "this is not a database, it is a lab notebook page with enough bytes to have a header\n";
  CHECK_THAT(message_of([&] { Store::open(text); }), Catch::Contains(text.string()));

  const auto missing = dir.path / "missing.sqlite";
  CHECK_THAT(message_of([&] { Store::open(missing, {.must_exist = true}); }),
             Catch::Contains(missing.string() + ": no such store"));
  CHECK_FALSE(std::filesystem::exists(missing));
}

TEST_CASE("the store file is in WAL mode with foreign keys enforced", "[store]") {
  TempDir dir;
  const auto file = dir.path / "runs.sqlite";
  auto store = Store::open(file);
  SQLite::Database db(file.string(), SQLite::OPEN_READONLY);
  CHECK(db.execAndGet("PRAGMA journal_mode").getString() == "wal");
  CHECK_THAT(message_of([&] {
               store.add_stream(12345, {"Fn_N", "N", SampleType::f64, 50, "{}"});
             }),
             Catch::Contains("FOREIGN KEY"));
}

TEST_CASE("the visits of a reduction are stored with it and read back as written", "[store]") {
  TempDir dir;
  const auto file = dir.path / "runs.sqlite";
  ReductionRecord r;
  r.inputs = {InputRef{std::nullopt, "logs/semolina-14pct.csv", std::string(64, 'b')}};
  VisitRecord up{.log_index = 0,
                 .log_source = "logs/semolina-14pct.csv",
                 .setpoint_rpm = 20,
                 .rep = 1,
                 .leg = "up",
                 .visit_in_leg = 1,
                 .t_begin_s = 30.2,
                 .t_end_s = 44.8,
                 .t_mid_s = 37.5,
                 .elapsed_s = 37.5,
                 .strain = 1234.5678901234567,
                 .gamma_dot_per_s = 32.9,
                 .sigma_Pa = 8318.25,
                 .tau_Pa = 5084.125,
                 .ratio = 0.6112,
                 .ratio_se = 1.5e-4,
                 .row_json = R"({"leg":"up","temp_c_mean":21.5})"};
  VisitRecord down = up;
  down.leg = "down";
  down.visit_in_leg = 0;
  down.t_begin_s = 230.2;
  down.t_end_s = 244.8;
  down.t_mid_s = down.elapsed_s = 237.5;
  down.ratio_se = std::nullopt;  // undefined: stored as NULL, read back as nothing
  down.row_json = R"({"leg":"down"})";
  r.visits = {up, down};
  ReductionId rid = 0;
  {
    auto store = Store::open(file);
    rid = store.add_reduction(r);
  }
  auto store = Store::open(file);  // from the file, not from a cache
  const auto back = store.reduction(rid);
  REQUIRE(back.visits.size() == 2);
  CHECK(back.visits[0] == up);
  CHECK(back.visits[1] == down);
  CHECK_FALSE(back.visits[1].ratio_se.has_value());
  // A visit whose row is not JSON, or whose leg is not one of the three, is refused whole: the
  // reduction it came with is not stored either.
  auto bad = r;
  bad.visits[1].row_json = "{";
  CHECK_THAT(message_of([&] { store.add_reduction(bad); }),
             Catch::Contains("visits.row_json: expected a JSON document"));
  bad = r;
  bad.visits[0].leg = "sideways";
  CHECK_THAT(message_of([&] { store.add_reduction(bad); }), Catch::Contains("CHECK constraint failed"));
  SQLite::Database db(file.string(), SQLite::OPEN_READONLY);
  CHECK(db.execAndGet("SELECT count(*) FROM reductions").getInt() == 1);
  CHECK(db.execAndGet("SELECT count(*) FROM visits").getInt() == 2);
}
