#pragma once
// Helpers of the dry-run effect tests (test_cli_effects*.cpp): plans, a stated rising curve, and
// dry runs of the built binary into a fresh store followed by `rheo diagnose --run` on them.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace rheo::test::effects {

inline const std::filesystem::path out_dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-effects";
inline const std::string flat_curve = std::string(RHEO_SOURCE_DIR) + "/examples/dem-opalinski-2016-14pct.json";

// A plan of six speeds in `order` ("up" or "up-down"), two fills, a tare at every speed, at bed height δ.
inline std::filesystem::path plan_at(double height_mm, const std::string& order = "up") {
  std::filesystem::create_directories(out_dir);
  auto plan = out_dir / ("plan-" + std::to_string(static_cast<int>(height_mm)) + "mm-" + order + "-" +
                         std::to_string(::getpid()) + ".toml");
  std::ofstream(plan)
      << "[plan]\nmaterial = \"semolina\"\nmoisture_pct = 14.0\n[bed]\nheight_mm = " << height_mm
      << "\n[speeds]\nrpm = [5, 20, 50, 100, 200, 300]\norder = \"" << order
      << "\"\nmin_dwell_s = 15\nrecord_s = 15\n[tare]\nmode = \"prompt\"\nrecord_s = 10\n[repetitions]\ncount = 2\n";
  return plan;
}

// A curve that rises with the rate (τ/σ = 0.25 + 0.15 γ̇/(γ̇ + 50), stated here, not simulated),
// against which effects that move the rate axis or cap τ/σ have something to show; the bundled
// DEM curve is flat.
inline std::string rising_curve() {
  const auto path = out_dir / ("rising-curve-" + std::to_string(::getpid()) + ".json");
  nlohmann::json points = nlohmann::json::array();
  for (double g : {2.0, 4.0, 8.0, 15.0, 30.0, 60.0, 120.0, 250.0, 500.0, 1000.0})
    points.push_back({{"gamma_dot_per_s", g}, {"ratio", 0.25 + 0.15 * g / (g + 50)}});
  std::filesystem::create_directories(out_dir);
  std::ofstream(path) << nlohmann::json{{"sigma_Pa", 8000}, {"points", points}}.dump();
  return path.string();
}

// The bundled DEM curve with its packing loosening as the rate rises, by Δφ = 0.03 γ̇/(γ̇ + 150)
// beyond the DEM's (stated here, not the dilatancy candidate's linear law): the plant then raises the
// bed by up to 3 % at the top speed (δ φ conserved), and τ/σ is untouched.
inline std::string looser_curve() {
  auto j = nlohmann::json::parse(std::ifstream(flat_curve));
  for (auto& p : j["points"]) {
    const double g = p["gamma_dot_per_s"].get<double>();
    p["solid_fraction"] = p["solid_fraction"].get<double>() - 0.03 * g / (g + 150);
  }
  const auto path = out_dir / ("looser-curve-" + std::to_string(::getpid()) + ".json");
  std::filesystem::create_directories(out_dir);
  std::ofstream(path) << j.dump();
  return path.string();
}

struct Run {
  std::filesystem::path plan;
  std::string args;  // --effect ..., --added-load-N ...
};

// Dry runs of `runs` into a fresh store, then the diagnosis of all of them together against
// `diagnosis_curve` (by default the curve the bed followed).
inline nlohmann::json dry_run_and_diagnose(const std::string& name, const std::string& curve,
                                           const std::vector<Run>& runs, std::string diagnosis_curve = "") {
  if (diagnosis_curve.empty()) diagnosis_curve = curve;
  const auto db = out_dir / (name + "-" + std::to_string(::getpid()) + ".sqlite");
  std::filesystem::remove(db);
  std::string ids;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto dry = run_command(rheo_binary() + " dryrun --plan " + runs[k].plan.string() + " --db " + db.string() +
                                 " --simulated " + curve + " --speedup 25 --report " +
                                 (out_dir / (name + "-report")).string() + " " + runs[k].args);
    INFO(name << " dry run " << k + 1 << ": " << dry.err);
    REQUIRE(dry.exit_status == 0);
    ids += " --run " + std::to_string(k + 1);
  }
  const auto r = run_command(rheo_binary() + " diagnose --db " + db.string() + ids + " --simulated " + diagnosis_curve +
                             " --json - -q");
  INFO(name << " diagnosis: " << r.err);
  REQUIRE(r.exit_status == 0);
  return nlohmann::json::parse(r.out);
}

inline bool names(const nlohmann::json& j, const std::string& id) {
  const auto& e = j["effects"];
  return std::find(e.begin(), e.end(), id) != e.end();
}

}  // namespace rheo::test::effects
