// `rheo simulate` with the moist-grain parts as a user runs it: bad values refused before any
// work, naming the option and its range; a short wet strip that records its parts in the JSON.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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
  const auto angle =
      run_command(rheo_binary() + small_strip + " --extra-parts capillary_willett --contact-angle-deg 95");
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

TEST_CASE("rheo simulate reports each point's standard errors in the JSON and the table") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-simulate";
  std::filesystem::create_directories(dir);
  const auto json = (dir / "se.json").string();
  const auto r = run_command(rheo_binary() + small_strip + " --json " + json);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Contains("± SE") && Contains("blocks"));
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  REQUIRE(j["points"].size() == 1);
  const auto& p = j["points"][0];
  // Every key a point had before is still there.
  for (const char* key : {"gamma_dot_per_s", "ratio", "sigma_Pa", "tau_Pa", "solid_fraction", "steady", "strain"})
    CHECK(p.contains(key));
  REQUIRE(p["ratio_se"].is_number());
  REQUIRE(p["solid_fraction_se"].is_number());
  const double ratio_se = p["ratio_se"].get<double>(), phi_se = p["solid_fraction_se"].get<double>();
  CHECK(std::isfinite(ratio_se));
  CHECK(ratio_se > 0);
  CHECK(ratio_se < p["ratio"].get<double>());
  CHECK(std::isfinite(phi_se));
  CHECK(phi_se > 0);
  CHECK(phi_se < 0.05);
  CHECK(p["independent_blocks"].get<int>() >= 16);
  CHECK(p["se_plateau"].is_boolean());
  CHECK_FALSE(p.contains("target_se_met"));  // only with --target-se
}

TEST_CASE("rheo simulate --max-overlap-fraction is range-checked and recorded with the run") {
  for (const char* bad : {"0", "-0.1", "0.6", "nan"}) {
    const auto r = run_command(rheo_binary() + small_strip + " --max-overlap-fraction " + bad);
    INFO("--max-overlap-fraction " << bad << ": " << r.err);
    CHECK(r.exit_status != 0);
    CHECK_THAT(r.err, Contains("max-overlap-fraction") && Contains("(0, 0.5]"));
  }
  const auto json = (std::filesystem::temp_directory_path() / "rheo-test-max-overlap.json").string();
  const auto r = run_command(rheo_binary() + small_strip + " --max-overlap-fraction 0.12 --json " + json);
  REQUIRE(r.exit_status == 0);
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  CHECK(j["parameters"]["numerics"]["max-overlap-fraction"].get<double>() == 0.12);
}

TEST_CASE("rheo simulate refuses a bad spin-up option naming it and what is expected") {
  const auto mode = run_command(rheo_binary() + small_strip + " --spin-up fast");
  CHECK(mode.exit_status != 0);
  CHECK_THAT(mode.err, Contains("spin-up") && Contains("rescale or none") && Contains("'fast'"));
  const auto tol = run_command(rheo_binary() + small_strip + " --balance-tolerance 0");
  CHECK(tol.exit_status != 0);
  CHECK_THAT(tol.err, Contains("balance-tolerance") && Contains("(0, 1)"));
  const auto limit = run_command(rheo_binary() + small_strip + " --max-spin-up-strain -1");
  CHECK(limit.exit_status != 0);
  CHECK_THAT(limit.err, Contains("max-spin-up-strain") && Contains("[0, 1000]"));
}

namespace {
// small_strip without its rate, in what LAMMPS 2021 can run (no rolling part, no local damping,
// e < 1), at kappa 2000: the jump to 300 1/s passes the 5 % overlap bound at kappa 1000.
const std::string lammps_strip =
    " simulate --particles 160 --strip-length-mm 2 --min-layer-diameters 10 --kappa 2000"
    " --normal-stress-Pa 2000 --max-strain 0.3 --transient-strain 0.05 --sample-strain 0.01"
    " --settle-time-s 0.001 --compaction-time-s 0.001 --quiet --mu 0.4 --mu-rol 0 --damping 0 --restitution 0.3";

// The "run N" lines of a LAMMPS input, in order.
std::vector<std::uint64_t> run_lengths(const std::filesystem::path& in_shear) {
  std::ifstream in(in_shear);
  std::vector<std::uint64_t> runs;
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("run ", 0) == 0 && line.find("post no") == std::string::npos)
      runs.push_back(std::stoull(line.substr(4)));
  return runs;
}
}  // namespace

TEST_CASE("rheo simulate --lammps --lammps-like runs each rate for exactly our run's steps, spin-up included") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-simulate-lammps-like";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string strip = lammps_strip + " --rates 100,300";
  const auto ours = (dir / "ours.json").string();
  REQUIRE(run_command(rheo_binary() + strip + " --json " + ours).exit_status == 0);
  const auto r =
      run_command(rheo_binary() + strip + " --lammps " + (dir / "lammps").string() + " --lammps-like " + ours);
  REQUIRE(r.exit_status == 0);
  std::ifstream in(ours);
  const auto points = nlohmann::json::parse(in)["points"];
  REQUIRE(points.size() == 2);
  const auto runs = run_lengths(dir / "lammps" / "in.shear");
  // preparation runs none (the strip is read as prepared); each rate: transient, then the record
  REQUIRE(runs.size() == 4);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto transient = points[k]["transient_steps"].get<std::uint64_t>();
    CHECK(runs[2 * k] == transient);
    CHECK(runs[2 * k + 1] == points[k]["steps"].get<std::uint64_t>() - transient);
    CHECK(points[k]["transient_strain"].get<double>() >= 0.05 - 1e-9);  // at least the strip's transient
  }
  // The rescale of the second rate is written for LAMMPS too, and not for the first.
  std::ifstream shear(dir / "lammps" / "in.shear");
  const std::string text((std::istreambuf_iterator<char>(shear)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Contains("variable spin_f equal ${wall_velocity_1}/${wall_velocity_0}"));
  CHECK_THAT(text, !Contains("${wall_velocity_0}/"));
  // A curve of other rates is refused, naming the file and the field.
  const auto bad = run_command(rheo_binary() + lammps_strip + " --rates 100,200 --lammps " + (dir / "bad").string() +
                               " --lammps-like " + ours);
  CHECK(bad.exit_status != 0);
  CHECK_THAT(bad.err, Contains("ours.json") && Contains("points[1].gamma_dot_per_s") && Contains("200"));
}

TEST_CASE("rheo simulate --spin-up none writes no rescale for LAMMPS") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-simulate-spin-up-none";
  std::filesystem::remove_all(dir);
  const auto r = run_command(rheo_binary() + lammps_strip + " --rates 100,300 --spin-up none --lammps " + dir.string());
  REQUIRE(r.exit_status == 0);
  std::ifstream shear(dir / "in.shear");
  const std::string text((std::istreambuf_iterator<char>(shear)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, !Contains("spin_f"));
  CHECK(run_lengths(dir / "in.shear").size() == 4);
}

TEST_CASE("rheo simulate --target-se refuses values outside (0, 1) naming the option") {
  for (const char* bad : {"0", "-0.01", "1", "1.5", "nan"}) {
    const auto r = run_command(rheo_binary() + small_strip + " --target-se " + bad);
    INFO("--target-se " << bad << ": " << r.err);
    CHECK(r.exit_status != 0);
    CHECK_THAT(r.err, Contains("--target-se") && Contains("(0, 1)"));
    CHECK_THAT(r.err, !Contains("tau/sigma ="));  // refused before any work
  }
}

TEST_CASE("rheo simulate --target-se runs a rate longer than without and meets the target or says max-strain") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-simulate";
  std::filesystem::create_directories(dir);
  // The same strip after a transient of 0.3 and up to a strain of 5, seed 3 (about 2 s).
  const std::string strip =
      " simulate --particles 160 --strip-length-mm 2 --min-layer-diameters 10 --rates 100 --kappa 1000"
      " --normal-stress-Pa 2000 --max-strain 5 --transient-strain 0.3 --sample-strain 0.01"
      " --settle-time-s 0.001 --compaction-time-s 0.001 --quiet --seed 3";
  const auto plain_json = (dir / "plain.json").string(), target_json = (dir / "target.json").string();
  REQUIRE(run_command(rheo_binary() + strip + " --json " + plain_json).exit_status == 0);
  const auto r = run_command(rheo_binary() + strip + " --target-se 0.05 --json " + target_json);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Contains("SE_target"));
  std::ifstream plain_in(plain_json), target_in(target_json);
  const auto plain = nlohmann::json::parse(plain_in)["points"][0];
  const auto target = nlohmann::json::parse(target_in)["points"][0];
  CHECK(target["strain"].get<double>() > plain["strain"].get<double>());
  CHECK(target["target_se"] == 0.05);
  const double relative = target["ratio_se"].get<double>() / target["ratio"].get<double>();
  if (target["target_se_met"].get<bool>()) {
    CHECK(relative < 0.05);
    CHECK(target["se_plateau"] == true);
    CHECK_THAT(r.out, Contains(" met"));
  } else {
    CHECK(target["strain"].get<double>() >= 5 * 0.999);
    CHECK_THAT(r.out, Contains("NOT met (max-strain)"));
  }
  // A target the strip cannot reach by its max-strain (0.3) says so.
  const auto hard = run_command(rheo_binary() + small_strip + " --target-se 0.001");
  REQUIRE(hard.exit_status == 0);
  CHECK_THAT(hard.out, Contains("NOT met (max-strain)"));
}
