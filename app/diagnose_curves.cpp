#include "app/diagnose_curves.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/sha256.hpp"
#include "profile/rig_profile.hpp"
#include "sim/curve.hpp"
#include "sim/material_file.hpp"

namespace rheo::app {

std::vector<diagnose::SimulatedCurve> curves_from_files(const std::vector<std::string>& paths) {
  std::vector<diagnose::SimulatedCurve> curves;
  for (const auto& path : paths) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(fmt::format("{}: cannot open the simulated curve", path));
    nlohmann::json j;
    try {
      in >> j;
    } catch (const nlohmann::json::parse_error& e) {
      throw std::runtime_error(fmt::format("{}: not JSON: {}", path, e.what()));
    }
    curves.push_back(diagnose::simulated_curve_from_json(j, path));
  }
  return curves;
}

nlohmann::json dem_curve_json(const DemRequest& r, store::Store* db,
                              const std::function<void(const std::string&)>& say) {
  sim::SimulationConfig config;
  sim::apply_material_file(r.material_file, config);
  const auto rig = profile::resolve_profile(r.profile);
  if (r.strip_length_mm) config.cell.strip_length_mm = *r.strip_length_mm;
  if (config.cell.strip_length_mm <= 0) config.cell.strip_length_mm = M_PI * rig.geometry.mean_diameter_mm / 10;
  config.cell.normal_stress_Pa = r.sigma_Pa;
  if (r.particles) config.cell.particles = *r.particles;
  if (r.threads) config.numerics.threads = *r.threads;
  if (r.seed) config.numerics.seed = *r.seed;
  if (r.adjust) r.adjust(config);
  sim::validate(config, r.material_file);
  // Log-spaced rates a little beyond the range, so that interpolation never extrapolates.
  std::vector<double> rates;
  const double lo = r.rate_low_per_s / 1.15, hi = r.rate_high_per_s * 1.15;
  for (int k = 0; k < r.rates; ++k) rates.push_back(lo * std::pow(hi / lo, static_cast<double>(k) / (r.rates - 1)));
  nlohmann::json key = {{"parameters", sim::parameters_json(config)}, {"rates", rates}};
  const std::string hash = sha256_hex(key.dump());
  if (db) {
    for (const auto id : db->list_simulations()) {
      const auto rec = db->simulation(id);
      if (rec.kind != "dem-curve-for-diagnosis") continue;
      const auto p = nlohmann::json::parse(rec.parameters_json);
      if (p.value("cache_key", "") != hash) continue;
      say(fmt::format("rheo diagnose: the DEM curve for these parameters is stored (simulation {}), not run again",
                      id));
      auto j = nlohmann::json::parse(rec.result_json);
      j["cache"] = {{"source", fmt::format("{} simulation {}", db->file().string(), id)}, {"hash", hash}};
      return j;
    }
  }
  say(fmt::format("rheo diagnose: running the DEM ({} grains, {} rates from {:.3g} to {:.3g} 1/s at σ {:.0f} Pa{})",
                  config.cell.particles, rates.size(), rates.front(), rates.back(), r.sigma_Pa,
                  config.material.extra_parts.empty()
                      ? ""
                      : fmt::format(", with {}", fmt::join(config.material.extra_parts, ", "))));
  const sim::Curve curve = sim::run_curve(config, rates, say);
  nlohmann::json j = sim::curve_json(config, curve);
  if (db) {
    store::SimulationRecord rec;
    rec.kind = "dem-curve-for-diagnosis";
    key["cache_key"] = hash;
    rec.parameters_json = key.dump();
    rec.seed = static_cast<std::int64_t>(config.numerics.seed);
    rec.result_json = j.dump();
    const auto id = db->add_simulation(rec);
    say(fmt::format("rheo diagnose: stored the DEM curve as simulation {}", id));
  }
  j["cache"] = {{"source", fmt::format("DEM of {} (hash {})", r.material_file, hash.substr(0, 12))}, {"hash", hash}};
  return j;
}

diagnose::SimulatedCurve dem_curve(const DemRequest& r, store::Store* db,
                                   const std::function<void(const std::string&)>& say) {
  const auto j = dem_curve_json(r, db, say);
  return diagnose::simulated_curve_from_json(j, j["cache"]["source"].get<std::string>());
}

}  // namespace rheo::app
