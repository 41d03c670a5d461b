#include "sweep/plan.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "sim/config_options.hpp"
#include "sim/curve.hpp"
#include "sim/material_file.hpp"

namespace rheo::sweep {

Plan plan_sweep(const Design& design, const PlanBase& base) {
  sim::SimulationConfig material;
  if (!base.material_file.empty()) sim::apply_material_file(base.material_file, material);
  const auto points = design_points(design);
  Plan plan;
  plan.design = design;
  plan.rates_per_s = design.rates_per_s;
  for (std::size_t k = 0; k < points.size(); ++k)
    for (const double sigma : design.normal_stresses_Pa)
      for (const std::uint64_t seed : design.dem_seeds) {
        PlannedRun run;
        run.index = plan.runs.size();
        run.point = static_cast<int>(k);
        run.normal_stress_Pa = sigma;
        run.dem_seed = seed;
        run.free_values = points[k];
        sim::ConfigOverrides overrides = design.overrides;
        for (std::size_t j = 0; j < design.free.size(); ++j)
          overrides.numbers["--" + design.free[j].name] = points[k][j];
        overrides.numbers["--normal-stress-Pa"] = sigma;
        overrides.seed = seed;
        if (base.threads) overrides.threads = base.threads;
        run.config = material;
        sim::apply_overrides(overrides, run.config, design.source, "numerics.");
        if (run.config.cell.strip_length_mm <= 0) run.config.cell.strip_length_mm = base.default_strip_length_mm;
        const std::string source =
            fmt::format("{} point {} (sigma_n = {} Pa, DEM seed {}){}", design.source, k + 1, sigma, seed,
                        base.material_file.empty() ? "" : " with " + base.material_file);
        sim::validate(run.config, source);
        run.parameters = sim::parameters_json(run.config);
        run.parameters["sweep"] = sweep_block(design, run);
        run.identity = run_identity(run.parameters, plan.rates_per_s);
        plan.runs.push_back(std::move(run));
      }
  return plan;
}

std::string run_identity(nlohmann::json parameters, const std::vector<double>& rates_per_s) {
  parameters.erase("sweep");
  if (parameters.contains("numerics") && parameters["numerics"].is_object()) parameters["numerics"].erase("threads");
  // nlohmann::json keeps object keys sorted and prints doubles so that they read back exactly:
  // the text is canonical.
  return nlohmann::json{{"parameters", parameters}, {"rates_per_s", rates_per_s}}.dump();
}

std::string stored_run_identity(const std::string& kind, const std::string& parameters_json,
                                const std::string& result_json) {
  if (kind != "dem-shear-cell-2d") return "";
  const auto parameters = nlohmann::json::parse(parameters_json, nullptr, false);
  const auto result = nlohmann::json::parse(result_json, nullptr, false);
  if (!parameters.is_object() || !result.is_object() || !result.contains("points") || !result["points"].is_array())
    return "";
  std::vector<double> rates;
  for (const auto& p : result["points"]) {
    if (!p.is_object() || !p.contains("gamma_dot_per_s") || !p["gamma_dot_per_s"].is_number()) return "";
    rates.push_back(p["gamma_dot_per_s"].get<double>());
  }
  return run_identity(parameters, rates);
}

nlohmann::json sweep_block(const Design& design, const PlannedRun& run) {
  nlohmann::json free = nlohmann::json::object();
  for (std::size_t j = 0; j < design.free.size(); ++j) free[design.free[j].name] = run.free_values[j];
  return {{"name", design.name},
          {"point", run.point},
          {"design_sha256", design.sha256},
          {"design", std::string(to_string(design.kind))},
          {"free", free}};
}

}  // namespace rheo::sweep
