// `rheo simulate` with the moist-grain parts as a user runs it: bad values refused before any
// work, naming the option and its range; a short wet strip that records its parts in the JSON.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "run_command.hpp"

using namespace rheo::test;
using Catch::Matchers::Contains;

namespace {
// 160 grains on a 2 mm strip at kappa = 1000, one rate, strain 0.3: about a second of work.
const std::string small_strip =
    " simulate --particles 160 --strip-length-mm 2 --min-layer-diameters 10 --rates 100 --kappa 1000"
    " --normal-stress-Pa 2000 --max-strain 0.3 --transient-strain 0.05 --sample-strain 0.01"
    " --settle-time-s 0.001 --compaction-time-s 0.001 --quiet";
}  // namespace

TEST_CASE("rheo simulate refuses a bad moist-grain option naming it and its range") {
  const auto angle = run_command(rheo_binary() + small_strip + " --extra-parts capillary_willett --contact-angle-deg 95");
  CHECK(angle.exit_status != 0);
  CHECK_THAT(angle.err, Contains("contact-angle-deg") && Contains("[0, 90)") && Contains("got 95"));
  const auto moisture = run_command(rheo_binary() + small_strip + " --moisture-pct -3");
  CHECK(moisture.exit_status != 0);
  CHECK_THAT(moisture.err, Contains("moisture-pct") && Contains("[0, 60)"));
  const auto part = run_command(rheo_binary() + small_strip + " --extra-parts capillary_bridge");
  CHECK(part.exit_status != 0);
  CHECK_THAT(part.err, Contains("unknown contact part 'capillary_bridge'") && Contains("capillary_willett"));
}

TEST_CASE("rheo simulate --extra-parts runs a short wet strip and records the parts and their parameters") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-simulate";
  std::filesystem::create_directories(dir);
  const auto json = (dir / "wet.json").string();
  const auto r = run_command(rheo_binary() + small_strip +
                             " --extra-parts capillary_willett,bridge_viscous --surface-tension 0.3"
                             " --contact-angle-deg 0 --bridge-volume-fraction 0.02 --viscosity-Pa-s 0.01 --json " +
                             json);
  REQUIRE(r.exit_status == 0);
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  const auto& m = j["parameters"]["material"];
  CHECK(m["extra-parts"] == nlohmann::json::array({"capillary_willett", "bridge_viscous"}));
  CHECK(m["surface-tension"] == 0.3);
  CHECK(m["viscosity-Pa-s"] == 0.01);
  // eta = 0.01 Pa s at h_min = 0.1 um makes the squeeze dashpot the stiffest part of the law.
  CHECK(j["time_step_limited_by"] == "bridge_viscous");
  REQUIRE(j["points"].size() == 1);
  CHECK(j["points"][0]["ratio"].get<double>() > 0.3);  // 0.40 with these bridges, 0.16 dry (seed 1)
}
