// The runner's dispatch without MPI: a stand-in for another rank (it runs what it is given when
// polled) must get runs, have its results stored by the runner, and be told to stop; a second
// sweep over the same store finds nothing to do.
#include "sweep/runner.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "store/store.hpp"
#include "tests/store/temp_dir.hpp"

using namespace rheo;
using Catch::Matchers::Contains;

namespace {

// 160 grains on a 2 mm strip, one rate, strain 0.3: about a second per run.
const std::string tiny = R"(
[sweep]
name = "runner test"
design = "sobol"
points = 3
dem_seeds = [1]
rates_per_s = [200]
normal_stress_Pa = [2000]
[numerics]
particles = 160
strip-length-mm = 2
min-layer-diameters = 10
kappa = 2000
max-strain = 0.3
transient-strain = 0.05
sample-strain = 0.01
settle-time-s = 0.001
compaction-time-s = 0.001
[free.mu]
low = 0.2
high = 0.6
)";

class StandInRank : public sweep::Peers {
 public:
  StandInRank(const sweep::Plan& plan, const sweep::Provenance& provenance) : plan_(plan), provenance_(provenance) {}
  int count() const override { return 1; }
  std::optional<Message> poll() override {
    if (stopped_) return std::nullopt;
    if (!asked_) {
      asked_ = true;
      return Message{1, std::nullopt};
    }
    if (!assigned_) return std::nullopt;
    const auto index = *assigned_;
    assigned_.reset();
    ++runs_done;
    return Message{1, sweep::execute_run(plan_, plan_.runs[index], provenance_, 1)};
  }
  void assign(int rank, std::optional<std::size_t> run) override {
    CHECK(rank == 1);
    if (!run) stopped_ = true;
    assigned_ = run;
  }
  int runs_done = 0;
  bool stopped() const { return stopped_; }

 private:
  const sweep::Plan& plan_;
  sweep::Provenance provenance_;
  bool asked_ = false, stopped_ = false;
  std::optional<std::size_t> assigned_;
};

}  // namespace

TEST_CASE("run_sweep hands runs to the other ranks, stores their results and stops them") {
  test::TempDir dir;
  const auto plan = sweep::plan_sweep(sweep::parse_design(tiny, "tiny.toml"), {"", 29.8, std::nullopt});
  const sweep::Provenance provenance{"opalinski-2016", "abc"};
  auto db = store::Store::open(dir.path / "s.sqlite");
  StandInRank other(plan, provenance);
  std::ostringstream progress;
  const auto summary = sweep::run_sweep(plan, db, provenance, &other, &progress);
  INFO(progress.str());
  CHECK(summary.total == 3);
  CHECK(summary.stored == 3);
  CHECK(summary.failed == 0);
  CHECK(other.stopped());
  CHECK(other.runs_done >= 1);  // it asked first, so the first run it was given went there
  CHECK_THAT(progress.str(), Contains("on rank 1") && Contains("[3/3]") && Contains("left"));
  const auto ids = db.list_simulations();
  REQUIRE(ids.size() == 3);
  std::vector<double> friction;
  for (const auto id : ids) {
    const auto record = db.simulation(id);
    CHECK(record.kind == "dem-shear-cell-2d");
    CHECK(record.seed == 1);
    CHECK(record.profile_sha256 == "abc");
    const auto parameters = nlohmann::json::parse(record.parameters_json);
    const auto result = nlohmann::json::parse(record.result_json);
    auto without_sweep = parameters;
    without_sweep.erase("sweep");
    CHECK(result["parameters"] == without_sweep);  // the result is `rheo simulate --json`'s
    CHECK(result["profile"] == "opalinski-2016");
    friction.push_back(parameters["material"]["mu"].get<double>());
  }
  // Sobol 1/2, 3/4, 1/4 of [0.2, 0.6], in whatever order the two ranks finished them.
  std::sort(friction.begin(), friction.end());
  CHECK(friction[0] == Approx(0.3));
  CHECK(friction[1] == Approx(0.4));
  CHECK(friction[2] == Approx(0.5));
  CHECK(sweep::runs_to_do(plan, db).empty());
  StandInRank idle(plan, provenance);
  const auto again = sweep::run_sweep(plan, db, provenance, &idle, nullptr);
  CHECK(again.already_stored == 3);
  CHECK(again.stored == 0);
  CHECK(idle.stopped());
  CHECK(idle.runs_done == 0);
}
