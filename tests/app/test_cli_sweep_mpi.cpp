// `mpirun -np 2 rheo sweep` gives the same runs as one process, run by run: rank 0 stores what
// both ranks ran; with --refine both ranks plan the same suggested design. (The DEM is deterministic, so each run is
// bit-for-bit the same wherever it ran.)
#include <catch2/catch.hpp>

#include "tiny_emulator.hpp"

using namespace rheo::test;
using Catch::Matchers::Contains;

TEST_CASE("mpirun -np 2 rheo sweep stores the same runs as a single process") {
  const auto dir = fresh_dir("cli-sweep-mpi");
  const auto one = (dir / "one.sqlite").string(), two = (dir / "two.sqlite").string();
  const auto design = write_file(dir / "d.toml", tiny_design("mpi",
                                                             "design = \"lhs\"\npoints = 3\nseed = 4\n"
                                                             "dem_seeds = [1, 2]",
                                                             "[100, 300]") +
                                                     "[free.mu]\nlow = 0.2\nhigh = 0.8\n"
                                                     "[free.mu-rol]\nlow = 0.0\nhigh = 0.3\n");
  const auto single = run_command(rheo_binary() + " sweep --design " + design.string() + " --db " + one);
  INFO(single.err);
  REQUIRE(single.exit_status == 0);
  const auto mpi = run_command(std::string(RHEO_MPIEXEC) + " --allow-run-as-root --oversubscribe -np 2 " +
                               rheo_binary() + " sweep --design " + design.string() + " --db " + two);
  INFO(mpi.err);
  REQUIRE(mpi.exit_status == 0);
  CHECK_THAT(mpi.out, Contains("6 runs: 0 stored before, 6 stored now, 0 failed") && Contains("on 2 rank(s)"));
  CHECK_THAT(mpi.err, Contains("on rank 1"));  // the second rank did runs
  const auto a = runs_of(one), b = runs_of(two);
  REQUIRE(a.size() == 6);
  REQUIRE(b.size() == 6);
  for (const auto& [key, run] : a) {
    INFO(key);
    REQUIRE(b.count(key) == 1);
    CHECK(b.at(key) == run);  // parameters (sweep block included: same design file) and result
  }
}

TEST_CASE("mpirun -np 2 rheo sweep --refine plans one design on both ranks and one process resumes it") {
  const auto dir = fresh_dir("cli-sweep-mpi-refine");
  const auto emulator = tiny_emulator(dir).string();
  const auto db = (dir / "m.sqlite").string();
  const auto refine = " sweep --refine " + emulator + " --runs 3 --refine-seed 2 --db " + db;
  const auto mpi =
      run_command(std::string(RHEO_MPIEXEC) + " --allow-run-as-root --oversubscribe -np 2 " + rheo_binary() + refine);
  INFO(mpi.err);
  REQUIRE(mpi.exit_status == 0);
  CHECK_THAT(mpi.out, Contains("3 runs: 0 stored before, 3 stored now, 0 failed") && Contains("on 2 rank(s)"));
  // Rank 0 alone says where it wrote the design.
  const auto said = mpi.err.find("design written to");
  REQUIRE(said != std::string::npos);
  CHECK(mpi.err.find("design written to", said + 1) == std::string::npos);
  CHECK(std::filesystem::exists(dir / "m-refine-3-2.toml"));
  const auto again = run_command(rheo_binary() + refine + " -q");
  INFO(again.err);
  CHECK_THAT(again.out, Contains("3 runs: 3 stored before, 0 stored now"));
}
