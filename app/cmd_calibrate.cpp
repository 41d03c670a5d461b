// `rheo calibrate LOG...|reduced.json|curve.json --emulator E`: μ, μ_rol and C fitted to a measured
// τ/σ(γ̇) curve through the DEM emulator, with 95 % intervals, their correlation (and a warning
// where two trade off), R² and RMSE as the paper reports them; --per-rate fits speed by speed
// (the paper's Fig. 10); --confirm-dem re-runs the DEM at the optimum.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "app/commands.hpp"
#include "app/emulator_file.hpp"
#include "core/version.hpp"
#include "emulator/calibrate.hpp"
#include "forcelog/read.hpp"
#include "profile/rig_profile.hpp"
#include "reduction/reduce.hpp"
#include "report/gnuplot.hpp"
#include "report/points.hpp"
#include "sim/curve.hpp"
#include "sim/material_file.hpp"

namespace rheo::app {
namespace {

struct CalibrateArgs {
  std::vector<std::string> inputs, free, fix;
  std::string emulator, json_path, plot_path, material, profile;
  std::optional<double> moisture;
  std::optional<int> dem_particles, dem_threads;
  std::uint64_t seed = 1, dem_seed = 7;
  bool per_rate = false, confirm_dem = false, quiet = false;
};

struct MeasuredGroup {
  std::string label;
  std::optional<double> moisture;
  std::vector<emulator::MeasuredPoint> points;
  bool from_dem = false;
};

double number_or(const nlohmann::json& p, const char* key, double fallback) {
  return p.contains(key) && p[key].is_number() ? p[key].get<double>() : fallback;
}

// The measured curves, grouped by material and moisture: reduced points (rheo reduce --json), a
// DEM curve (rheo simulate --json, for tests of the calibration), or force logs reduced here.
std::vector<MeasuredGroup> measured_groups(const CalibrateArgs& a, const emulator::Emulator& e) {
  std::map<std::string, MeasuredGroup> groups;
  std::vector<std::string> logs;
  auto add_reduced = [&](const nlohmann::json& array, const std::string& source) {
    std::size_t k = 0;
    for (const auto& p : array) {
      ++k;
      const std::string where = fmt::format("{}: point {}", source, k);
      for (const char* key : {"gamma_dot_per_s", "sigma_Pa", "ratio"})
        if (!p.contains(key) || !p[key].is_number())
          throw std::runtime_error(
              fmt::format("{}: expected a number for \"{}\" (the JSON of rheo reduce --json)", where, key));
      emulator::MeasuredPoint m;
      m.gamma_dot_per_s = p["gamma_dot_per_s"].get<double>();
      m.sigma_Pa = p["sigma_Pa"].get<double>();
      m.ratio = p["ratio"].get<double>();
      const double sd = number_or(p, "ratio_sd", 0);
      const double n = number_or(p, "n_reps", 1);
      // The SE of the mean over the repetitions.
      m.ratio_se = n > 1 ? sd / std::sqrt(n) : sd;
      const std::optional<double> w = p.contains("moisture_pct") && p["moisture_pct"].is_number()
                                          ? std::optional(p["moisture_pct"].get<double>())
                                          : std::nullopt;
      const std::string material = p.value("material", std::string("measured"));
      const std::string label = w ? fmt::format("{} {:g} %", material, *w) : material;
      auto& g = groups[label];
      g.label = label;
      g.moisture = w;
      g.points.push_back(m);
    }
  };
  for (const auto& path : a.inputs) {
    const auto ext = std::filesystem::path(path).extension().string();
    if (ext != ".json") {
      logs.push_back(path);
      continue;
    }
    std::ifstream in(path);
    if (!in) throw std::runtime_error(fmt::format("{}: cannot open the file", path));
    nlohmann::json j;
    try {
      in >> j;
    } catch (const nlohmann::json::parse_error& ex) {
      throw std::runtime_error(fmt::format("{}: not JSON: {}", path, ex.what()));
    }
    if (j.is_array()) {
      add_reduced(j, path);
    } else if (j.is_object() && j.value("kind", "") == "dem-shear-cell-2d" && j.contains("points")) {
      // A DEM curve as the "measurement": each point scatters by its blocked SE and the DEM's
      // seed-to-seed part the SE does not see (the emulator's nugget).
      MeasuredGroup g;
      g.label = path;
      g.from_dem = true;
      const double nugget = e.ratio_process().nugget_sd();
      for (const auto& p : j["points"]) {
        emulator::MeasuredPoint m;
        m.gamma_dot_per_s = number_or(p, "gamma_dot_per_s", 0);
        m.sigma_Pa = number_or(p, "sigma_Pa", 0);
        m.ratio = number_or(p, "ratio", 0);
        const double se = number_or(p, "ratio_se", 0);
        m.ratio_se = std::sqrt(se * se + nugget * nugget);
        g.points.push_back(m);
      }
      groups[path] = g;
    } else {
      throw std::runtime_error(
          fmt::format("{}: expected the points of rheo reduce --json (an array) or a curve of rheo "
                      "simulate --json",
                      path));
    }
  }
  if (!logs.empty()) {
    std::vector<forcelog::ForceLog> parsed;
    std::vector<profile::RigProfile> rigs;
    forcelog::ReadOptions options;
    options.check_rig = a.profile.empty();
    for (const auto& path : logs) {
      parsed.push_back(forcelog::read_forcelog(path, options));
      rigs.push_back(profile::resolve_profile(a.profile.empty() ? parsed.back().rig : a.profile));
    }
    const auto reduced = reduction::reduce_logs(parsed, rigs, {});
    add_reduced(report::points_json(reduced), fmt::format("{}", fmt::join(logs, ", ")));
  }
  std::vector<MeasuredGroup> out;
  for (auto& [label, g] : groups) {
    std::sort(g.points.begin(), g.points.end(),
              [](const auto& x, const auto& y) { return x.gamma_dot_per_s < y.gamma_dot_per_s; });
    if (a.moisture && !(g.moisture && std::abs(*g.moisture - *a.moisture) < 1e-9)) continue;
    out.push_back(g);
  }
  if (out.empty())
    throw std::runtime_error("rheo calibrate: no measured curve" +
                             std::string(a.moisture ? " at that --moisture" : ""));
  if (out.size() > 1) {
    std::string labels;
    for (const auto& g : out) labels += "\n  " + g.label;
    throw std::runtime_error(
        "rheo calibrate: the inputs hold more than one curve; calibrate one at a time (--moisture "
        "W):" +
        labels);
  }
  return out;
}

double median_sigma(const std::vector<emulator::MeasuredPoint>& points) {
  std::vector<double> s;
  for (const auto& p : points) s.push_back(p.sigma_Pa);
  std::nth_element(s.begin(), s.begin() + static_cast<long>(s.size() / 2), s.end());
  return s[s.size() / 2];
}

// The DEM at the optimum (the training runs' strip and numerics), at the measurement's median σ_n
// and its rates: the real fit beside the emulator's.
nlohmann::json confirm_with_dem(const CalibrateArgs& a, const emulator::Emulator& e, const emulator::Calibration& c,
                                const std::vector<emulator::MeasuredPoint>& measured) {
  sim::SimulationConfig config;
  sim::apply_material_file(a.material, config);
  const auto dem = e.provenance.value("dem", nlohmann::json::object());
  if (dem.contains("particles")) config.cell.particles = dem["particles"].get<int>();
  if (dem.contains("strip-length-mm")) config.cell.strip_length_mm = dem["strip-length-mm"].get<double>();
  if (dem.contains("stiffness-scale")) config.numerics.stiffness_scale = dem["stiffness-scale"].get<double>();
  if (dem.contains("force")) config.numerics.force = dem["force"].get<bool>();
  if (dem.contains("steady-count")) config.protocol.steady_count = dem["steady-count"].get<int>();
  if (dem.contains("max-strain")) config.protocol.max_strain = dem["max-strain"].get<double>();
  if (a.dem_particles) config.cell.particles = *a.dem_particles;
  if (a.dem_threads) config.numerics.threads = *a.dem_threads;
  config.numerics.seed = a.dem_seed;
  auto set = [&](const std::string& name, double v) {
    if (name == "mu")
      config.material.friction = v;
    else if (name == "mu-rol")
      config.material.rolling_friction = v;
    else if (name == "damping")
      config.material.local_damping = v;
  };
  for (const auto& [name, v] : e.fixed_parameters()) set(name, v);
  for (const auto& [name, v] : c.held) set(name, v);
  for (const auto& [name, p] : c.parameters) set(name, p.value);
  const double sigma = median_sigma(measured);
  config.cell.normal_stress_Pa = sigma;
  if (config.cell.strip_length_mm <= 0) {
    const auto rig = profile::resolve_profile(a.profile.empty() ? "opalinski-2016" : a.profile);
    config.cell.strip_length_mm = M_PI * rig.geometry.mean_diameter_mm / 10;
  }
  sim::validate(config, a.material);
  // The used points' rates, mapped to the DEM's σ at equal I (γ̇ √(σ_sim/σ_n)), run fast to slow.
  std::vector<double> rates;
  for (const auto& p : c.points) rates.push_back(p.measured.gamma_dot_per_s * std::sqrt(sigma / p.measured.sigma_Pa));
  std::vector<double> order = rates;
  std::sort(order.rbegin(), order.rend());
  if (!a.quiet)
    std::cerr << fmt::format("rheo calibrate: the DEM at the optimum ({} grains, {} rates at σ {:.0f} Pa)...\n",
                             config.cell.particles, order.size(), sigma);
  const auto curve = sim::run_curve(config, order, [&](const std::string& line) {
    if (!a.quiet) std::cerr << "  " << line << "\n";
  });
  std::map<double, double> by_rate;
  for (const auto& p : curve.points) by_rate[p.gamma_dot_per_s] = p.ratio;
  std::vector<double> ys, ds;
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const double r = by_rate.at(rates[i]);
    ys.push_back(c.points[i].measured.ratio);
    ds.push_back(r);
    points.push_back({{"gamma_dot_per_s", c.points[i].measured.gamma_dot_per_s},
                      {"dem_ratio", r},
                      {"emulator_ratio", c.points[i].emulator_mean},
                      {"ratio", c.points[i].measured.ratio}});
  }
  const auto q = emulator::fit_quality(ys, ds);
  return {{"r_squared", q.r_squared},
          {"rmse", q.rmse},
          {"points", points},
          {"seed", a.dem_seed},
          {"particles", config.cell.particles},
          {"sigma_Pa", sigma},
          {"curve", sim::curve_json(config, curve)}};
}

void draw(const std::string& path, const emulator::Emulator& e, const emulator::Calibration& c,
          const std::vector<emulator::RateFit>& per_rate, const std::string& label, const nlohmann::json& dem) {
  report::Figure fig;
  fig.panel_width_px = 720;
  fig.title =
      fmt::format("{}: calibrated through the emulator, R^2 = {:.3f}, RMSE = {:.4f}", label, c.r_squared, c.rmse);
  report::Panel curve;
  curve.title = "";
  for (const auto& n : c.names)
    curve.title += fmt::format("{}{} = {:.3g} [{:.3g}, {:.3g}]", curve.title.empty() ? "" : ", ", n,
                               c.parameters.at(n).value, c.parameters.at(n).ci95_low, c.parameters.at(n).ci95_high);
  curve.x_label = "shear rate (1/s)";
  curve.y_label = "tau / sigma";
  curve.log_x = true;
  report::Series measured{"measured (bars: SE)", {}, {}, {}, "points"};
  for (const auto& p : c.points) {
    measured.x.push_back(p.measured.gamma_dot_per_s);
    measured.y.push_back(p.measured.ratio);
    measured.y_error.push_back(p.measured.ratio_se);
  }
  // The emulator's curve at the optimum, at the measurement's median σ_n, on a fine grid of rates.
  std::vector<double> x(e.inputs().size());
  for (std::size_t k = 0; k < e.inputs().size(); ++k) {
    const auto& name = e.inputs()[k].name;
    if (c.parameters.count(name))
      x[k] = c.parameters.at(name).value;
    else if (c.held.count(name))
      x[k] = c.held.at(name);
  }
  std::vector<emulator::MeasuredPoint> used;
  for (const auto& p : c.points) used.push_back(p.measured);
  const double sigma = median_sigma(used);
  const auto li = *e.input_index(emulator::log_inertial_number);
  const auto si = e.input_index("normal-stress-Pa");
  if (si) x[*si] = sigma;
  report::Series mean{"emulator at the optimum", {}, {}, {}, "lines"}, lo{"emulator 95 % band", {}, {}, {}, "lines"},
      hi{"", {}, {}, {}, "lines"};
  const double g0 = c.points.front().measured.gamma_dot_per_s, g1 = c.points.back().measured.gamma_dot_per_s;
  for (int k = 0; k <= 60; ++k) {
    const double g = g0 * std::pow(g1 / g0, k / 60.0);
    // I = γ̇ d √(ρ_p/σ_n) (GDR MiDi 2004).
    x[li] = std::log10(g * e.particle_d_mm * 1e-3 * std::sqrt(e.particle_density_kg_m3 / sigma));
    const auto p = e.predict_ratio(x.data());
    mean.x.push_back(g), mean.y.push_back(p.mean);
    lo.x.push_back(g), lo.y.push_back(p.mean - 1.96 * p.sd);
    hi.x.push_back(g), hi.y.push_back(p.mean + 1.96 * p.sd);
  }
  curve.series = {measured, mean, lo, hi};
  if (!dem.is_null()) {
    report::Series d{
        fmt::format("DEM at the optimum (R^2 = {:.3f})", dem["r_squared"].get<double>()), {}, {}, {}, "linespoints"};
    for (const auto& p : dem["points"]) {
      d.x.push_back(p["gamma_dot_per_s"].get<double>());
      d.y.push_back(p["dem_ratio"].get<double>());
    }
    curve.series.push_back(d);
  }
  fig.panels.push_back(curve);
  if (!per_rate.empty()) {
    // The paper's Fig. 10: the parameter fitted at each speed on its own.
    report::Panel pr;
    pr.title = fmt::format("{} fitted speed by speed (others at the whole-curve fit)", per_rate.front().name);
    pr.x_label = "shear rate (1/s)";
    pr.y_label = per_rate.front().name;
    pr.log_x = true;
    report::Series s{per_rate.front().name, {}, {}, {}, "linespoints"};
    report::Series low{"95 % interval (likelihood ratio)", {}, {}, {}, "lines"}, high{"", {}, {}, {}, "lines"};
    for (const auto& f : per_rate) {
      s.x.push_back(f.gamma_dot_per_s);
      s.y.push_back(f.value.value);
      low.x.push_back(f.gamma_dot_per_s);
      low.y.push_back(f.value.ci95_low);
      high.x.push_back(f.gamma_dot_per_s);
      high.y.push_back(f.value.ci95_high);
    }
    report::Series whole{"whole-curve fit",
                         {g0, g1},
                         {c.parameters.at(per_rate.front().name).value, c.parameters.at(per_rate.front().name).value},
                         {},
                         "lines"};
    pr.series = {s, low, high, whole};
    fig.panels.push_back(pr);
  }
  const auto files = report::draw_figure(fig, path);
  std::cerr << "rheo calibrate: figure " << files.png.string() << " and " << files.svg.string() << "\n";
}

void run_calibrate(const CalibrateArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  const auto e = read_emulator(a.emulator);
  if (a.confirm_dem && a.material.empty())
    throw std::runtime_error("rheo calibrate: --confirm-dem needs --material M (the material file the DEM runs)");
  const auto groups = measured_groups(a, e);
  const auto& g = groups.front();
  emulator::CalibrationOptions options;
  options.seed = a.seed;
  for (const auto& f : a.free) options.free.push_back(f);
  for (const auto& f : a.fix) {
    const auto eq = f.find('=');
    if (eq == std::string::npos)
      throw std::runtime_error(fmt::format("rheo calibrate: --fix '{}': expected NAME=VALUE, e.g. mu-rol=0.2", f));
    try {
      options.fixed[f.substr(0, eq)] = std::stod(f.substr(eq + 1));
    } catch (const std::exception&) {
      throw std::runtime_error(fmt::format("rheo calibrate: --fix '{}': expected a number after '='", f));
    }
  }
  const auto c = emulator::calibrate(e, g.points, options);
  std::vector<emulator::RateFit> per_rate;
  if (a.per_rate) per_rate = emulator::calibrate_per_rate(e, c, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json j = emulator::calibration_json(c);
  j["curve"] = g.label;
  j["inputs"] = a.inputs;
  j["emulator"] = a.emulator;
  j["emulator_provenance"] = e.provenance;
  j["software_version"] = software_version();
  j["seconds"] = seconds;
  if (a.per_rate) j["per_rate"] = emulator::per_rate_json(per_rate);
  nlohmann::json dem;
  if (a.confirm_dem) {
    dem = confirm_with_dem(a, e, c, g.points);
    j["confirm_dem"] = dem;
  }

  std::ostream& out = a.json_path == "-" ? std::cerr : std::cout;
  if (!a.quiet) {
    out << fmt::format("{}: {} points ({} outside the emulator's range), intervals by {}{}\n", g.label, c.points.size(),
                       c.outside_range, c.interval_method, c.why_mcmc.empty() ? "" : " (" + c.why_mcmc + ")");
    out << fmt::format("{:<10} {:>9} {:>22}\n", "parameter", "value", "95 % interval");
    for (const auto& n : c.names) {
      const auto& p = c.parameters.at(n);
      out << fmt::format("{:<10} {:>9.4f}   [{:>8.4f}, {:>8.4f}]\n", n, p.value, p.ci95_low, p.ci95_high);
    }
    for (const auto& [n, v] : c.held) out << fmt::format("{:<10} {:>9.4f}   held (not fitted)\n", n, v);
    out << "correlation:\n";
    for (std::size_t i = 0; i < c.names.size(); ++i) {
      out << fmt::format("  {:<8}", c.names[i]);
      for (std::size_t k = 0; k < c.names.size(); ++k)
        out << fmt::format(" {:>+6.2f}", c.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)));
      out << "\n";
    }
    out << fmt::format(
        "emulator fit: R² = {:.4f}, RMSE = {:.4f}, χ² = {:.1f} over {} points ({:.2f} s, {} likelihood "
        "evaluations)\n",
        c.r_squared, c.rmse, c.chi2, c.points.size(), seconds, c.likelihood_evaluations);
    if (!dem.is_null())
      out << fmt::format("DEM at the optimum: R² = {:.4f}, RMSE = {:.4f} (seed {}, {} grains)\n",
                         dem["r_squared"].get<double>(), dem["rmse"].get<double>(), a.dem_seed,
                         dem["particles"].get<int>());
    for (const auto& w : c.warnings) out << "warning: " << w << "\n";
    if (a.per_rate) {
      out << fmt::format("per rate ({} alone, the others at the whole-curve fit):\n", per_rate.front().name);
      for (const auto& f : per_rate)
        out << fmt::format("  {:>8.3g} 1/s  {:.4f} [{:.4f}, {:.4f}]{}\n", f.gamma_dot_per_s, f.value.value,
                           f.value.ci95_low, f.value.ci95_high, f.at_bound ? "  (at the range's edge)" : "");
    }
  }
  if (!a.json_path.empty()) {
    if (a.json_path == "-") {
      std::cout << j.dump(2) << "\n";
    } else {
      std::ofstream f(a.json_path);
      if (!f) throw std::runtime_error("cannot write " + a.json_path);
      f << j.dump(2) << "\n";
    }
  }
  if (!a.plot_path.empty()) draw(a.plot_path, e, c, per_rate, g.label, dem);
}

}  // namespace

void add_calibrate_command(CLI::App& rheo) {
  auto a = std::make_shared<CalibrateArgs>();
  auto* cmd = rheo.add_subcommand("calibrate",
                                  "fit mu, mu-rol and damping to a measured curve through the DEM emulator, with 95 % "
                                  "intervals and their correlation");
  cmd->add_option("INPUT", a->inputs,
                  "force logs, the JSON of rheo reduce --json, or a DEM curve (rheo simulate --json)")
      ->required();
  cmd->add_option("--emulator", a->emulator, "emulator file (rheo emulator build)")->required();
  cmd->add_option("--free", a->free, "parameters to fit (default: the emulator's free ones), e.g. mu,mu-rol")
      ->delimiter(',');
  cmd->add_option("--fix", a->fix, "values of the emulator's other parameters, NAME=VALUE (default: mid-range)")
      ->delimiter(',');
  cmd->add_option("--moisture", a->moisture, "which curve, when the inputs hold several moistures");
  cmd->add_flag("--per-rate", a->per_rate, "also fit the first free parameter speed by speed (the paper's Fig. 10)");
  cmd->add_option("--json", a->json_path, "write the calibration as JSON ('-' = standard output)");
  cmd->add_option("--plot", a->plot_path, "figure of the fit (and the per-rate fit), PNG and SVG");
  cmd->add_option("--profile", a->profile, "rig profile (file or id) instead of the logs' `rig`");
  cmd->add_option("--seed", a->seed, "seed of the fit's starts and the chain")->capture_default_str();
  cmd->add_flag("--confirm-dem", a->confirm_dem, "re-run the DEM at the optimum and report its fit (needs --material)");
  cmd->add_option("--material", a->material, "material file for --confirm-dem");
  cmd->add_option("--dem-particles", a->dem_particles, "grains of the confirming DEM (default: the training runs')");
  cmd->add_option("--dem-threads", a->dem_threads, "threads of the confirming DEM");
  cmd->add_option("--dem-seed", a->dem_seed, "seed of the confirming DEM")->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "print nothing but errors (and the JSON with --json -)");
  cmd->callback([a] { run_calibrate(*a); });
}

}  // namespace rheo::app
