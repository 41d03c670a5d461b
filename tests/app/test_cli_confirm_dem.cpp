// `rheo diagnose --confirm-dem` end to end (issue 10, "Done when"): recordings made with the DEM
// with capillary bridges on — its curves at three normal stresses, each followed by the bed of a
// dry run (the plant model, the instrument's noise, fills, tares) with the matching dead weight on
// the plate, into one store — diagnosed against the plain DEM. The diagnosis must name
// capillary_cohesion, and the DEM run again with capillary_willett at the mapped parameters must
// bring the DEM's RMSE against the recording down by at least half. The speeds matter: at 45, 100
// and 200 rpm (16 Dec 2026) the diagnosis named bridge_lubrication instead (capillary_cohesion's
// ΔBIC −13.3 against the −14 to be named, though its held-out RMSE was the best), because the
// small strip's own scatter (SE 0.015-0.02 per point) gives the recording a rate structure. Since
// the diagnosis takes the curves' SEs as one error per simulated point (17 Dec 2026), three fresh
// runs named capillary_cohesion at ΔBIC −17.5 to −17.7, no rival reaching −14 — at 30, 90 and
// 180 rpm. With the DEM's spin-up fix (17 Dec 2026: velocities rescaled at each rate change) the
// same three speeds gave `unidentifiable` [bridge_lubrication −18.5, capillary_cohesion −18.0]:
// three rates over one decade do not separate a rate-independent cohesion from a rate-proportional
// lubrication on a strip this noisy. Five speeds, 15-240 rpm (the DEM at 20-480 1/s), do:
// capillary_cohesion at −20.9, the next candidate at −2.9, and the DEM's RMSE 0.056 -> 0.017.
// In some runs the recording's bed heights also show the bridges' looser packing (the wet strip's
// φ is 0.012-0.028 below the dry strip's, more so at the high rates: Rognon et al.'s cohesive
// dilation), which `dilatancy` explains; since candidates that move different measurements are no
// longer rivals (17 Dec 2026), both are then named and the DEM confirms the one it has a part for.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "run_command.hpp"

using namespace rheo::test;

namespace {

const std::filesystem::path out_dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-confirm-dem";

// A small strip (200 grains over 3 mm, about 11 diameters high) at a fixed stiffness that is
// κ ≈ 1000 at 8 kPa and ≈ 500 at 22 kPa (hence force), and the blow-up guard at 10 % of the
// smaller radius (at 5 % a wall grain's impact at 22 kPa with bridges tripped it): cheap, and the
// same for every run.
std::string strip_toml(const std::string& name, const std::string& extra_material) {
  return "name = \"" + name + "\"\n[material]\n" + extra_material + R"(density = 1550.0
shear-modulus-Pa = 5.09e9
poisson = 0.2
mu = 0.5
mu-rol = 0.0
rolling-model = "none"
damping = 0.0
restitution = 0.5
contact-angle-deg = 40
bridge-volume-fraction = 0.02
[cell]
particles = 200
diameter-min-mm = 0.16
diameter-max-mm = 0.20
diameter-mean-mm = 0.18
diameter-sd-mm = 0.01
thickness-mm = 0.18
normal-stress-Pa = 8000.0
strip-length-mm = 3.0
min-layer-diameters = 10
[numerics]
stiffness-scale = 0.0199
force = true
max-overlap-fraction = 0.1
[protocol]
settle-time-s = 0.002
compaction-time-s = 0.002
)";
}

void write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  REQUIRE(out.good());
}

}  // namespace

TEST_CASE(
    "a recording made with capillary bridges in the DEM is named capillary_cohesion and the DEM with "
    "capillary_willett meets it",
    "[cli][diagnose][confirm-dem]") {
  std::filesystem::remove_all(out_dir);
  std::filesystem::create_directories(out_dir);
  const auto plain = out_dir / "plain.toml", wet = out_dir / "wet.toml", plan = out_dir / "plan.toml";
  write(plain, strip_toml("confirm-test-strip", ""));
  // Bridges of Γ = 0.5 N/m: F0 = π d Γ cos 40° = 2.2e-4 N, a Bond number F0/(σ d t) of 0.8 at 8.3 kPa.
  write(wet, strip_toml("confirm-test-wet", "extra-parts = [\"capillary_willett\"]\nsurface-tension = 0.5\n"));
  write(plan,
        "[plan]\nmaterial = \"semolina\"\nmoisture_pct = 14.0\n[bed]\nheight_mm = 3.0\n"
        "[speeds]\nrpm = [15, 30, 60, 120, 240]\nmin_dwell_s = 15\nrecord_s = 20\n"
        "[tare]\nmode = \"prompt\"\nrecord_s = 15\n[repetitions]\ncount = 2\n");
  const auto db = out_dir / "confirm.sqlite";
  // Dead weights of 0, 12 and 30 N: σ_n = (W + 1.5 N at rest + load − tare)/A ≈ 8.3, 14.0, 22.6 kPa.
  const std::vector<std::pair<double, double>> load_sigma = {{0, 8272}, {12, 14017}, {30, 22634}};
  int seed = 1;
  for (const auto& [load, sigma] : load_sigma) {
    const auto curve = out_dir / ("wet-" + std::to_string(static_cast<int>(sigma)) + ".json");
    const auto sim = run_command(rheo_binary() + " simulate --material " + wet.string() + " --rates 20,45,100,220,480" +
                                 " --normal-stress-Pa " + std::to_string(sigma) + " --quiet --json " + curve.string());
    INFO(sim.err);
    REQUIRE(sim.exit_status == 0);
    const auto dry =
        run_command(rheo_binary() + " dryrun --plan " + plan.string() + " --db " + db.string() + " --simulated " +
                    curve.string() + " --added-load-N " + std::to_string(load) + " --seed " + std::to_string(seed++) +
                    " --speedup 100 --report " + (out_dir / "dryrun").string());
    INFO(dry.err);
    REQUIRE(dry.exit_status == 0);
  }
  const auto report = out_dir / "report";
  const auto r = run_command(rheo_binary() + " diagnose --db " + db.string() + " --run 1 --run 2 --run 3 --material " +
                             plain.string() + " --dem-rates 5 --confirm-dem --json - -q --report " + report.string());
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(r.out);
  INFO(j.dump(2));
  CHECK(j["verdict"] == "effect");
  REQUIRE(!j["effects"].empty());
  CHECK(std::find(j["effects"].begin(), j["effects"].end(), "capillary_cohesion") != j["effects"].end());
  for (const auto& e : j["effects"]) CHECK((e == "capillary_cohesion" || e == "dilatancy"));
  REQUIRE(j.contains("dem_confirmation"));
  const auto& c = j["dem_confirmation"];
  REQUIRE(c["part"] == "capillary_willett");
  for (const char* key : {"rmse_before", "rmse_after", "r_squared_before", "r_squared_after"})
    CHECK(c[key].is_number());
  CHECK(c["parameters"]["surface_tension_N_m"].get<double>() > 0);
  CHECK(c["levels"].size() == 3);
  CHECK(!c["mapping"].get<std::string>().empty());
  // The issue's criterion: the DEM with the part halves the DEM's RMSE against the recording.
  CHECK(c["rmse_after"].get<double>() <= 0.5 * c["rmse_before"].get<double>());
  CHECK(c["r_squared_after"].get<double>() > c["r_squared_before"].get<double>());
  CHECK(c["reproduces"] == true);
  CHECK(std::filesystem::file_size(report / "diagnosis.png") > 1000);

  // A second confirmation runs no DEM: every curve is in the store.
  const auto again =
      run_command(rheo_binary() + " diagnose --db " + db.string() + " --run 1 --run 2 --run 3 --material " +
                  plain.string() + " --dem-rates 5 --confirm-dem --json -");
  REQUIRE(again.exit_status == 0);
  CHECK(again.err.find("running the DEM") == std::string::npos);
  CHECK(nlohmann::json::parse(again.out)["dem_confirmation"]["rmse_after"] == c["rmse_after"]);
}

TEST_CASE("the DEM confirmation needs a material file and an effect without a DEM part says so without running it",
          "[cli][diagnose][confirm-dem]") {
  const auto dir = out_dir / "no-part";
  std::filesystem::remove_all(dir);
  const auto made = run_command(rheo_binary() + " prove make --cases 8 --seed 1 --out " + dir.string());
  REQUIRE(made.exit_status == 0);
  std::string logs;  // case 4: a shear band at two bed heights (named shear_localisation)
  for (const auto& e : std::filesystem::directory_iterator(dir / "case-004"))
    if (e.path().extension() == ".csv") logs += " " + e.path().string();
  const std::string curve = std::string(RHEO_SOURCE_DIR) + "/examples/dem-opalinski-2016-14pct.json";
  const auto missing = run_command(rheo_binary() + " diagnose" + logs + " --simulated " + curve + " --confirm-dem");
  CHECK(missing.exit_status == 1);
  CHECK(missing.err.find("--confirm-dem needs --material") != std::string::npos);
  const auto r = run_command(rheo_binary() + " diagnose" + logs + " --simulated " + curve + " --material " +
                             std::string(RHEO_SOURCE_DIR) + "/sim/materials/opalinski-2016-table2.toml" +
                             " --confirm-dem --json - -q");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["effects"][0] == "shear_localisation");
  CHECK(j["dem_confirmation"]["part"].is_null());
  CHECK(j["dem_confirmation"]["why_not"].get<std::string>().find("no contact part") != std::string::npos);
}
