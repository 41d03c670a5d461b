// `rheo sweep` as a user runs it: a sweep stores each run once, a grown design runs only what is
// new, a run stored by `rheo simulate --db` counts as done, bad designs are refused before any
// work, and `rheo store merge` joins two stores.
#include <catch2/catch.hpp>

#include "sweep_fixture.hpp"

using namespace rheo::test;
using Catch::Matchers::Contains;

TEST_CASE("rheo sweep stores each run once and a grown design runs only the new runs") {
  const auto dir = fresh_dir("cli-sweep");
  const auto db = (dir / "s.sqlite").string();
  const auto one_seed = write_file(dir / "one.toml", tiny_design("grow",
                                                                 "design = \"sobol\"\npoints = 2\n"
                                                                 "dem_seeds = [1]") +
                                                         "[free.mu]\nlow = 0.2\nhigh = 0.6\n");
  const auto two_seeds = write_file(dir / "two.toml", tiny_design("grow",
                                                                  "design = \"sobol\"\npoints = 2\n"
                                                                  "dem_seeds = [1, 3]") +
                                                          "[free.mu]\nlow = 0.2\nhigh = 0.6\n");
  const auto first = run_command(rheo_binary() + " sweep --design " + one_seed.string() + " --db " + db);
  INFO(first.err);
  REQUIRE(first.exit_status == 0);
  CHECK_THAT(first.out, Contains("2 runs: 0 stored before, 2 stored now, 0 failed"));
  CHECK_THAT(first.err, Contains("[2/2] point 2") && Contains("left"));
  const auto grown = run_command(rheo_binary() + " sweep -q --design " + two_seeds.string() + " --db " + db);
  REQUIRE(grown.exit_status == 0);
  CHECK_THAT(grown.out, Contains("4 runs: 2 stored before, 2 stored now"));
  CHECK(grown.err.empty());  // -q
  const auto again = run_command(rheo_binary() + " sweep -q --design " + two_seeds.string() + " --db " + db);
  REQUIRE(again.exit_status == 0);
  CHECK_THAT(again.out, Contains("4 runs: 4 stored before, 0 stored now"));
  const auto runs = runs_of(db);
  REQUIRE(runs.size() == 4);
  for (const auto& [key, run] : runs) {
    const auto& parameters = run.parameters;
    const auto& result = run.result;
    CHECK(parameters["sweep"]["name"] == "grow");
    CHECK(parameters["sweep"]["free"]["mu"] == parameters["material"]["mu"]);
    CHECK(result["kind"] == "dem-shear-cell-2d");
    CHECK(result["points"].size() == 1);
    CHECK(result["points"][0]["ratio_se"].get<double>() > 0);
  }
  const auto listed = run_command(rheo_binary() + " sweep --list --design " + two_seeds.string() + " --db " + db);
  CHECK_THAT(listed.out, Contains("stored") && !Contains(" no\n"));
}

TEST_CASE("rheo sweep skips a run that rheo simulate --db stored with the same parameters") {
  const auto dir = fresh_dir("cli-sweep-simulate");
  const auto db = (dir / "s.sqlite").string();
  const auto simulate = run_command(
      rheo_binary() +
      " simulate --quiet --particles 160 --strip-length-mm 2 --min-layer-diameters 10 --kappa 2000 --max-strain 0.3"
      " --transient-strain 0.05 --sample-strain 0.01 --settle-time-s 0.001 --compaction-time-s 0.001"
      " --normal-stress-Pa 2000 --rates 200 --mu 0.4 --mu-rol 0.1 --seed 1 --db " +
      db);
  INFO(simulate.err);
  REQUIRE(simulate.exit_status == 0);
  const auto design = write_file(dir / "d.toml", tiny_design("after simulate",
                                                             "design = \"points\"\n"
                                                             "dem_seeds = [1]") +
                                                     "[[point]]\nmu = 0.4\nmu-rol = 0.1\n"
                                                     "[[point]]\nmu = 0.5\nmu-rol = 0.1\n");
  const auto sweep = run_command(rheo_binary() + " sweep -q --design " + design.string() + " --db " + db);
  INFO(sweep.err);
  REQUIRE(sweep.exit_status == 0);
  CHECK_THAT(sweep.out, Contains("2 runs: 1 stored before, 1 stored now"));
}

TEST_CASE("rheo sweep refuses a bad design before any work, naming the file, the key and the range") {
  const auto dir = fresh_dir("cli-sweep-bad");
  const auto db = dir / "s.sqlite";
  const auto bad = write_file(dir / "bad.toml", tiny_design("bad",
                                                            "design = \"sobol\"\npoints = 2\n"
                                                            "dem_seeds = [1]") +
                                                    "[free.mu]\nlow = 0.6\nhigh = 0.2\n");
  const auto r = run_command(rheo_binary() + " sweep --design " + bad.string() + " --db " + db.string());
  CHECK(r.exit_status != 0);
  CHECK_THAT(r.err, Contains("bad.toml") && Contains("free.mu") && Contains("low < high"));
  CHECK_FALSE(std::filesystem::exists(db));  // refused before the store was created
  const auto value = write_file(dir / "value.toml", tiny_design("bad",
                                                                "design = \"sobol\"\npoints = 2\n"
                                                                "dem_seeds = [1]") +
                                                        "[free.restitution]\nlow = 0.5\nhigh = 1.5\n");
  const auto v = run_command(rheo_binary() + " sweep --design " + value.string() + " --db " + db.string());
  CHECK(v.exit_status != 0);
  CHECK_THAT(v.err, Contains("value.toml point") && Contains("restitution"));
}

TEST_CASE("rheo store merge joins two stores and leaves out the runs the target holds") {
  const auto dir = fresh_dir("cli-store-merge");
  const auto a = (dir / "a.sqlite").string(), b = (dir / "b.sqlite").string(), all = (dir / "all.sqlite").string();
  const auto d1 =
      write_file(dir / "1.toml", tiny_design("m", "design = \"points\"\ndem_seeds = [1]") + "[[point]]\nmu = 0.3\n");
  const auto d2 = write_file(dir / "2.toml", tiny_design("m", "design = \"points\"\ndem_seeds = [1]") +
                                                 "[[point]]\nmu = 0.3\n[[point]]\nmu = 0.45\n");
  REQUIRE(run_command(rheo_binary() + " sweep -q --design " + d1.string() + " --db " + a).exit_status == 0);
  REQUIRE(run_command(rheo_binary() + " sweep -q --design " + d2.string() + " --db " + b).exit_status == 0);
  const auto merged = run_command(rheo_binary() + " store merge " + a + " " + b + " --into " + all);
  INFO(merged.err);
  REQUIRE(merged.exit_status == 0);
  CHECK_THAT(merged.out, Contains("a.sqlite: 1 simulation(s) copied, 0 already present") &&
                             Contains("b.sqlite: 1 simulation(s) copied, 1 already present") && Contains("2 in all"));
  const auto merged_runs = runs_of(all), b_runs = runs_of(b);
  REQUIRE(merged_runs.size() == 2);
  for (const auto& [key, run] : b_runs) {
    REQUIRE(merged_runs.count(key) == 1);
    CHECK(merged_runs.at(key).result == run.result);
  }
  // The merged store is complete: the sweep finds nothing to do.
  const auto resumed = run_command(rheo_binary() + " sweep -q --design " + d2.string() + " --db " + all);
  CHECK_THAT(resumed.out, Contains("2 stored before, 0 stored now"));
}
