// `rheo store merge`: shards joined with each run once, and sources merge cannot carry refused.
#include "sweep/merge.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "store/store.hpp"
#include "tests/store/temp_dir.hpp"

using namespace rheo;
using Catch::Matchers::Contains;

namespace {

store::SimulationRecord dem_run(double mu, double rate) {
  const nlohmann::json parameters = {
      {"material", {{"mu", mu}}}, {"numerics", {{"threads", 1}}}, {"sweep", {{"name", "s"}, {"point", 0}}}};
  const nlohmann::json result = {{"points", {{{"gamma_dot_per_s", rate}, {"ratio", mu / 2}}}}};
  store::SimulationRecord r;
  r.kind = "dem-shear-cell-2d";
  r.parameters_json = parameters.dump();
  r.seed = 1;
  r.result_json = result.dump();
  r.software_version = "rheo test";
  return r;
}

}  // namespace

TEST_CASE("merge_simulations copies each run once and keeps its provenance") {
  test::TempDir dir;
  {
    auto a = store::Store::open(dir.path / "a.sqlite");
    a.add_simulation(dem_run(0.3, 100));
    a.add_simulation(dem_run(0.5, 100));
    auto b = store::Store::open(dir.path / "b.sqlite");
    b.add_simulation(dem_run(0.5, 100));  // the same run again (a resumed shard)
    b.add_simulation(dem_run(0.5, 200));  // same parameters, other rate: another run
    auto other = dem_run(0.7, 100);
    other.parameters_json = nlohmann::json::parse(other.parameters_json).dump();
    auto threads = nlohmann::json::parse(other.parameters_json);
    threads["numerics"]["threads"] = 8;  // the same run made with 8 threads
    b.add_simulation(other);
    other.parameters_json = threads.dump();
    b.add_simulation(other);
  }
  auto into = store::Store::open(dir.path / "all.sqlite");
  const auto report = sweep::merge_simulations({dir.path / "a.sqlite", dir.path / "b.sqlite"}, into);
  REQUIRE(report.size() == 2);
  CHECK(report[0].copied == 2);
  CHECK(report[0].duplicates == 0);
  CHECK(report[1].copied == 2);
  CHECK(report[1].duplicates == 2);
  REQUIRE(into.list_simulations().size() == 4);
  const auto first = into.simulation(into.list_simulations().front());
  CHECK(first.software_version == "rheo test");
  CHECK(nlohmann::json::parse(first.parameters_json)["material"]["mu"] == 0.3);
  // Merging again adds nothing.
  const auto again = sweep::merge_simulations({dir.path / "a.sqlite", dir.path / "b.sqlite"}, into);
  CHECK(again[0].copied + again[1].copied == 0);
  CHECK(into.list_simulations().size() == 4);
}

TEST_CASE("merge_simulations refuses the target as a source and a source holding runs, copying nothing") {
  test::TempDir dir;
  {
    auto a = store::Store::open(dir.path / "a.sqlite");
    a.add_simulation(dem_run(0.3, 100));
    auto runs = store::Store::open(dir.path / "runs.sqlite");
    store::RunStart start;
    start.rig = "opalinski-2016";
    runs.begin_run(start);
  }
  auto into = store::Store::open(dir.path / "all.sqlite");
  CHECK_THROWS_WITH(sweep::merge_simulations({dir.path / "a.sqlite", dir.path / "runs.sqlite"}, into),
                    Contains("runs.sqlite") && Contains("1 run(s)") && Contains("simulations only"));
  CHECK(into.list_simulations().empty());
  CHECK_THROWS_WITH(sweep::merge_simulations({dir.path / "all.sqlite"}, into), Contains("is the store merged into"));
  CHECK_THROWS_WITH(sweep::merge_simulations({dir.path / "missing.sqlite"}, into), Contains("missing.sqlite"));
}
