#include "emulator/training.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "store/store.hpp"

namespace rheo::emulator {
namespace {

double finite_or_nan(const nlohmann::json& p, const char* key) {
  if (!p.contains(key) || !p[key].is_number()) return std::nan("");
  return p[key].get<double>();
}

double parameter(const nlohmann::json& par, const std::string& name, const std::string& where) {
  for (const char* section : {"material", "cell"})
    if (par.contains(section) && par[section].contains(name) && par[section][name].is_number())
      return par[section][name].get<double>();
  throw std::runtime_error(fmt::format("{}: parameters: expected a number for '{}'", where, name));
}

}  // namespace

TrainingSet training_from_records(const std::vector<std::pair<nlohmann::json, nlohmann::json>>& records,
                                  const std::vector<std::int64_t>& ids, const std::string& source) {
  TrainingSet t;
  std::map<std::string, std::set<double>> values;
  struct Run {
    std::map<std::string, double> parameters;
    std::int64_t id;
    std::uint64_t seed;
    const nlohmann::json* result;
  };
  std::vector<Run> runs;
  for (std::size_t r = 0; r < records.size(); ++r) {
    const auto& [par, result] = records[r];
    const std::string where = fmt::format("{} simulation {}", source, ids[r]);
    Run run{{}, ids[r], 0, &result};
    for (const auto& name : candidate_parameters()) {
      run.parameters[name] = parameter(par, name, where);
      values[name].insert(run.parameters[name]);
    }
    if (par.contains("numerics") && par["numerics"].contains("seed"))
      run.seed = par["numerics"]["seed"].get<std::uint64_t>();
    const double d = parameter(par, "diameter-mean-mm", where), rho = parameter(par, "density", where);
    if (t.runs == 0) {
      t.particle_d_mm = d;
      t.particle_density_kg_m3 = rho;
    } else if (std::abs(d - t.particle_d_mm) > 1e-9 * d || std::abs(rho - t.particle_density_kg_m3) > 1e-9 * rho) {
      throw std::runtime_error(
          fmt::format("{}: grains of d {} mm and ρ {} kg/m³, but the first run has {} mm and {} kg/m³: "
                      "one emulator is one material",
                      where, d, rho, t.particle_d_mm, t.particle_density_kg_m3));
    }
    if (par.contains("sweep") && par["sweep"].is_object()) {
      const auto& s = par["sweep"];
      const std::string name = s.contains("name") && s["name"].is_string()       ? s["name"].get<std::string>()
                               : s.contains("design") && s["design"].is_string() ? s["design"].get<std::string>()
                                                                                 : "";
      if (!name.empty() && t.design.find(name) == std::string::npos) t.design += (t.design.empty() ? "" : ", ") + name;
    }
    if (!result.contains("points") || !result["points"].is_array())
      throw std::runtime_error(fmt::format("{}: result: expected a \"points\" array (rheo simulate's curve)", where));
    if (t.runs == 0) {
      const auto& cell = par.value("cell", nlohmann::json::object());
      const auto& num = par.value("numerics", nlohmann::json::object());
      const auto& protocol = par.value("protocol", nlohmann::json::object());
      for (const char* key : {"particles", "strip-length-mm"})
        if (cell.contains(key)) t.dem[key] = cell[key];
      for (const char* key : {"stiffness-scale", "force"})
        if (num.contains(key)) t.dem[key] = num[key];
      for (const char* key : {"steady-count", "max-strain"})
        if (protocol.contains(key)) t.dem[key] = protocol[key];
    }
    runs.push_back(run);
    ++t.runs;
  }
  for (const auto& name : candidate_parameters()) {
    if (values[name].size() > 1)
      t.free.push_back(name);
    else if (!values[name].empty())
      t.fixed[name] = *values[name].begin();
  }
  std::set<double> rates;
  for (const auto& run : runs)
    for (const auto& p : (*run.result)["points"])
      if (p.contains("gamma_dot_per_s") && p["gamma_dot_per_s"].is_number())
        rates.insert(p["gamma_dot_per_s"].get<double>());
  t.rates_per_s.assign(rates.begin(), rates.end());
  t.normal_stresses_Pa.assign(values["normal-stress-Pa"].begin(), values["normal-stress-Pa"].end());
  // Pooled seed-to-seed SD: points of runs with identical parameters, grouped by rate.
  std::map<std::pair<std::vector<double>, double>, std::vector<std::pair<double, double>>> groups;
  for (const auto& run : runs) {
    for (const auto& p : (*run.result)["points"]) {
      TrainingPoint tp;
      tp.run = run.id;
      tp.seed = run.seed;
      for (const auto& name : t.free) tp.inputs[name] = run.parameters.at(name);
      // The nominal inertial number I = γ̇ d √(ρ_p/σ_n) (GDR MiDi 2004) of the wall speed over the gap
      // and the servo's normal stress: what a measured point has (its γ̇ is v/gap too). The point's
      // own "inertial_number" uses the band's shear rate, which a measurement does not know.
      const double I = finite_or_nan(p, "gamma_dot_per_s") * t.particle_d_mm * 1e-3 *
                       std::sqrt(t.particle_density_kg_m3 / run.parameters.at("normal-stress-Pa"));
      tp.ratio = finite_or_nan(p, "ratio");
      tp.ratio_se = finite_or_nan(p, "ratio_se");
      tp.solid_fraction = finite_or_nan(p, "solid_fraction");
      tp.solid_fraction_se = finite_or_nan(p, "solid_fraction_se");
      if (!(I > 0) || !std::isfinite(tp.ratio) || !std::isfinite(tp.solid_fraction) || !std::isfinite(tp.ratio_se) ||
          !std::isfinite(tp.solid_fraction_se)) {
        ++t.points_skipped;
        continue;
      }
      tp.inputs[log_inertial_number] = std::log10(I);
      t.points.push_back(tp);
      std::vector<double> key;
      for (const auto& name : candidate_parameters()) key.push_back(run.parameters.at(name));
      groups[{key, finite_or_nan(p, "gamma_dot_per_s")}].push_back({tp.ratio, tp.solid_fraction});
    }
  }
  double ss_ratio = 0, ss_phi = 0;
  std::size_t dof = 0;
  std::set<std::vector<double>> sets;
  for (const auto& [key, members] : groups) {
    if (members.size() < 2) continue;
    sets.insert(key.first);
    double mr = 0, mp = 0;
    for (const auto& [r, p] : members) mr += r, mp += p;
    mr /= static_cast<double>(members.size());
    mp /= static_cast<double>(members.size());
    for (const auto& [r, p] : members) ss_ratio += (r - mr) * (r - mr), ss_phi += (p - mp) * (p - mp);
    dof += members.size() - 1;
  }
  t.seed_sd_groups = sets.size();
  if (dof > 0) {
    t.seed_sd["ratio"] = std::sqrt(ss_ratio / static_cast<double>(dof));
    t.seed_sd["solid_fraction"] = std::sqrt(ss_phi / static_cast<double>(dof));
    t.seed_sd["dof"] = static_cast<double>(dof);
  }
  return t;
}

TrainingSet read_training(const std::string& db_path) {
  // Read only: a training store is often a file committed to the repository (the bundled
  // emulator's), which reading must not change.
  store::OpenOptions options;
  options.read_only = true;
  auto db = store::Store::open(db_path, options);
  std::vector<std::pair<nlohmann::json, nlohmann::json>> records;
  std::vector<std::int64_t> ids;
  std::set<std::string> versions;
  for (const auto id : db.list_simulations()) {
    const auto rec = db.simulation(id);
    if (rec.kind != "dem-shear-cell-2d") continue;
    versions.insert(rec.software_version);
    try {
      records.emplace_back(nlohmann::json::parse(rec.parameters_json), nlohmann::json::parse(rec.result_json));
    } catch (const nlohmann::json::parse_error& e) {
      throw std::runtime_error(fmt::format("{} simulation {}: not JSON: {}", db_path, id, e.what()));
    }
    ids.push_back(id);
  }
  if (records.empty())
    throw std::runtime_error(
        fmt::format("{}: no DEM run (kind \"dem-shear-cell-2d\", from rheo simulate --db or rheo "
                    "sweep) to train on",
                    db_path));
  auto t = training_from_records(records, ids, db_path);
  t.dem_software_versions.assign(versions.begin(), versions.end());
  return t;
}

}  // namespace rheo::emulator
