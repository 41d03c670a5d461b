#include "app/dem_confirmation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string_view>

#include "sim/material_file.hpp"
#include "sim/moist_parts.hpp"

namespace rheo::app {
namespace {

// Logs within this relative distance in normal stress (and equal moisture) are one DEM condition:
// within a log σ_n moves by a few per cent with the rate (the bed's dilatant push on the plate).
constexpr double same_sigma_fraction = 0.08;
// Contact lifetime t_c ≈ k_t / γ̇ in steady shear, k_t ≈ 0.1–1 (catalogue A1); we take 0.5
// [unverified: the middle of the catalogue's range].
constexpr double contact_lifetime_strains = 0.5;
// Slip speed at a contact v_t ≈ c_v γ̇ d, c_v ≈ 0.1–1 (catalogue A3); we take 0.3 [unverified].
constexpr double slip_speed_per_gamma_dot_d = 0.3;
// How much the strip's τ/σ moves per unit of the contact friction coefficient near μ = 0.5:
// dense 2D disks saturate, μ_eff ≈ 0.25 at μ_p = 0.4 and ≈ 0.28 at μ_p = 1 (da Cruz et al. 2005,
// catalogue B6), steeper below. 0.15 [unverified: the bulk-effect table of friction_rate in
// docs/dem.md measures it on our strip].
constexpr double ratio_per_contact_friction = 0.15;
// Boyer, Guazzelli & Pouliquen (2011): the small-J slope (μ_2 − μ_1)/J_0 = 0.38/0.005 = 76 turns
// the fitted viscous coefficient β (Δτ = β γ̇) into a liquid viscosity, as the candidate states.
constexpr double boyer_slope = 76;
// A bridge volume for the bridge parts when the material gives none (no moisture, f_V = 0).
constexpr double default_bridge_volume_fraction = 0.02;
// The secant step on Γ is taken when the strip's cohesion with the mapped Γ is off the fitted c by
// more than this: below it the step is within the small strip's noise (a point's τ/σ has an SE of
// 0.015-0.02 with bridges, about 10 % of the cohesion's share at 8 kPa).
constexpr double refine_beyond = 0.25;
// The part reproduces the recording when it closes at least this much of the gap between the
// plain DEM and the curve-level fit.
constexpr double reproduces_fraction = 0.5;
// ... and when the DEM's own RMSE against the recording at least halves (issue 10's criterion): a
// curve-level law that itself fits badly leaves a small gap that a part can "close" while the DEM
// still misses the recording (seen: 191 % of a gap of 0.004 closed, RMSE 0.064 -> 0.056).
constexpr double reproduces_rmse_share = 0.5;

double median(std::vector<double> x) {
  std::nth_element(x.begin(), x.begin() + static_cast<long>(x.size() / 2), x.end());
  return x[x.size() / 2];
}

std::vector<DemLevel> levels_of(const reduction::VisitTable& visits) {
  std::map<std::size_t, std::vector<double>> sigma_of_log;
  std::map<std::size_t, std::optional<double>> moisture_of_log;
  for (const auto& v : visits.visits) {
    sigma_of_log[v.log_index].push_back(v.stresses.sigma_Pa);
    moisture_of_log[v.log_index] = v.moisture_pct;
  }
  std::vector<std::pair<double, std::size_t>> order;
  for (const auto& [log, s] : sigma_of_log) order.emplace_back(median(s), log);
  std::sort(order.begin(), order.end());
  std::vector<DemLevel> levels;
  for (const auto& [sigma, log] : order) {
    const auto moisture = moisture_of_log[log];
    DemLevel* into = nullptr;
    for (auto& l : levels) {
      const bool same_moisture = l.moisture_pct.has_value() == moisture.has_value() &&
                                 (!moisture || std::abs(*l.moisture_pct - *moisture) < 0.05);
      if (same_moisture && std::abs(sigma - l.sigma_Pa) < same_sigma_fraction * l.sigma_Pa) into = &l;
    }
    if (!into) {
      levels.push_back({sigma, moisture, {}, 0, 0});
      into = &levels.back();
    }
    into->logs.push_back(log);
  }
  for (auto& l : levels) {
    std::vector<double> sigma;
    for (const auto& v : visits.visits)
      if (std::find(l.logs.begin(), l.logs.end(), v.log_index) != l.logs.end()) sigma.push_back(v.stresses.sigma_Pa);
    l.sigma_Pa = median(sigma);
    l.rate_low_per_s = std::numeric_limits<double>::infinity();
    for (const auto& v : visits.visits) {
      if (std::find(l.logs.begin(), l.logs.end(), v.log_index) == l.logs.end()) continue;
      // Same inertial number at the level's σ (GDR MiDi 2004), as the diagnosis's baseline maps.
      const double g = v.stresses.gamma_dot_per_s * std::sqrt(l.sigma_Pa / v.stresses.sigma_Pa);
      l.rate_low_per_s = std::min(l.rate_low_per_s, g);
      l.rate_high_per_s = std::max(l.rate_high_per_s, g);
    }
  }
  return levels;
}

// τ/σ of a `rheo simulate --json` curve at a rate: linear in log γ̇, held at the ends.
double ratio_at(const nlohmann::json& curve, double gamma_dot_per_s) {
  std::vector<std::pair<double, double>> p;
  for (const auto& point : curve["points"])
    p.emplace_back(point["gamma_dot_per_s"].get<double>(), point["ratio"].get<double>());
  std::sort(p.begin(), p.end());
  if (gamma_dot_per_s <= p.front().first) return p.front().second;
  if (gamma_dot_per_s >= p.back().first) return p.back().second;
  std::size_t k = 1;
  while (p[k].first < gamma_dot_per_s) ++k;
  const double w = std::log(gamma_dot_per_s / p[k - 1].first) / std::log(p[k].first / p[k - 1].first);
  return p[k - 1].second + w * (p[k].second - p[k - 1].second);
}

double mean_over_points(const std::vector<nlohmann::json>& curves, const char* key) {
  double sum = 0;
  int n = 0;
  for (const auto& c : curves)
    for (const auto& p : c["points"])
      if (p.contains(key) && p[key].is_number()) {
        sum += p[key].get<double>();
        ++n;
      }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

// The part a curve-level effect stands for, and how its parameters map onto the part's.
struct PartSetting {
  std::string part;
  nlohmann::json parameters;
  std::string mapping;
  std::function<void(sim::SimulationConfig&)> set;
};

double parameter(const diagnose::Diagnosis& d, const std::string& name) {
  const auto it = d.parameters.find(name);
  return it == d.parameters.end() ? std::numeric_limits<double>::quiet_NaN() : it->second.value;
}

// Plain DEM numbers the mappings need: its mean τ/σ, bulk solid fraction and coordination.
struct PlainStrip {
  double ratio = 0, solid_fraction = 0, coordination = 0;
};

// `refined_gamma`: the surface tension of the secant step (capillary only), instead of the mapping's.
std::optional<PartSetting> part_for(const diagnose::Diagnosis& d, const std::string& effect,
                                    const sim::SimulationConfig& material, const PlainStrip& plain,
                                    std::optional<double> refined_gamma) {
  const auto& m = material.material;
  const double t_m = material.cell.thickness_mm * 1e-3;
  const double d_m = material.cell.diameter_mean_mm * 1e-3;
  const double f_v =
      sim::bridge_volume_fraction(m) > 0 ? sim::bridge_volume_fraction(m) : default_bridge_volume_fraction;
  const std::string volume_note = sim::bridge_volume_fraction(m) > 0
                                      ? fmt::format("bridge volume f_V = {:.4g} from the material", f_v)
                                      : fmt::format("bridge volume f_V = {:g} assumed (the material gives none)", f_v);
  if (effect == "capillary_cohesion") {
    const double c = parameter(d, "cohesion_Pa");
    const double cos_theta = std::cos(m.contact_angle_deg * M_PI / 180);
    // 2D Rumpf: the Love-Weber mean stress of Z bridges per grain of force F at branch length d,
    // over grains of area fraction φ and thickness t, p_c = φ Z F / (π d t) (the 3D form is
    // Rumpf's (1 − ε) k F / (π d²), catalogue B8); friction turns it into c = μ_eff p_c
    // (Mohr-Coulomb: τ = μ (σ + p_c)). With Willett's F0 = π d Γ cos θ (equal grains, catalogue A1):
    // Γ = c t / (μ_eff φ Z cos θ), d cancels.
    const double gamma = c * t_m / (plain.ratio * plain.solid_fraction * plain.coordination * cos_theta);
    PartSetting s;
    s.part = "capillary_willett";
    const double gamma_used = std::min(refined_gamma.value_or(gamma), 0.5);
    s.parameters = {{"surface_tension_N_m", gamma_used},
                    {"contact_angle_deg", m.contact_angle_deg},
                    {"bridge_volume_fraction", f_v}};
    s.mapping = fmt::format(
        "cohesion c = {:.4g} Pa → surface tension Γ = c t / (μ_eff φ Z cos θ) = {:.4g} N/m by the 2D Rumpf relation "
        "(Love-Weber mean stress of Z bridges per grain, p_c = φ Z F0 / (π d t), c = μ_eff p_c; Willett's F0 = π d Γ "
        "cos θ; catalogue A1, B8) with the plain DEM's μ_eff = {:.3f}, φ = {:.3f}, Z = {:.2f}, t = {:.3g} mm, θ = "
        "{:g}°, "
        "{}",
        c, gamma, plain.ratio, plain.solid_fraction, plain.coordination, t_m * 1e3, m.contact_angle_deg, volume_note);
    if (gamma > 0.5) s.mapping += "; beyond the part's range of Γ (0.5 N/m): run at 0.5";
    if (refined_gamma)
      s.mapping += fmt::format("; refined on the DEM itself to Γ = {:.4g} N/m{} (see below)", *refined_gamma,
                               *refined_gamma > 0.5 ? ", beyond the range: run at 0.5" : "");
    double tau_f = 0;
    const double gamma_star = parameter(d, "gamma_star_per_s");
    if (std::isfinite(gamma_star)) {
      // Half the force lost where the contact lifetime k_t/γ̇* is τ_f ln 2 (catalogue A1's
      // F (1 − exp(−t_c/τ_f))); γ̇* is the DEM's rate at the recordings' σ, mapped by I.
      tau_f = contact_lifetime_strains / (gamma_star * std::log(2.0));
      s.parameters["formation_time_s"] = tau_f;
      s.mapping += fmt::format(
          "; cohesion lost about γ̇* = {:.4g} 1/s → formation time τ_f = k_t / (γ̇* ln 2) = {:.4g} s, "
          "k_t = {:g} [unverified] the contact lifetime in strains (catalogue A1)",
          gamma_star, tau_f, contact_lifetime_strains);
    }
    s.set = [gamma_used, f_v, tau_f](sim::SimulationConfig& config) {
      config.material.extra_parts.push_back("capillary_willett");
      config.material.surface_tension_N_m = gamma_used;
      config.material.bridge_volume_fraction = f_v;
      config.material.formation_time_s = tau_f;
    };
    return s;
  }
  if (effect == "bridge_lubrication") {
    const double beta = parameter(d, "viscous_coefficient_Pa_s");
    const double eta = beta / boyer_slope;
    PartSetting s;
    s.part = "bridge_viscous";
    s.parameters = {
        {"viscosity_Pa_s", eta}, {"bridge_volume_fraction", f_v}, {"lubrication_min_gap_m", m.lubrication_min_gap_m}};
    s.mapping = fmt::format(
        "viscous coefficient β = {:.4g} Pa s (Δτ = β γ̇) → liquid viscosity η = β / 76 = {:.4g} Pa s "
        "(Boyer, Guazzelli & Pouliquen 2011: small-J slope (μ_2 − μ_1)/J_0 = 0.38/0.005, as the "
        "candidate states; a suspension's law, not a pendular bed's [unverified here]), {}, h_min = "
        "{:g} m from the material",
        beta, eta, volume_note, m.lubrication_min_gap_m);
    if (d.parameters.contains("friction_rise"))
      s.mapping += "; the saturation (friction_rise) has no counterpart and is left out";
    s.set = [eta, f_v](sim::SimulationConfig& c) {
      c.material.extra_parts.push_back("bridge_viscous");
      c.material.viscosity_Pa_s = eta;
      c.material.bridge_volume_fraction = f_v;
    };
    return s;
  }
  if (effect == "rate_dependent_friction") {
    const double drop = parameter(d, "friction_drop"), gamma_c = parameter(d, "gamma_c_per_s");
    const double mu_s = m.friction;
    const double mu_d = std::clamp(mu_s - drop / ratio_per_contact_friction, 0.01, 10.0);
    const double v_c = slip_speed_per_gamma_dot_d * gamma_c * d_m;
    PartSetting s;
    s.part = "friction_rate";
    s.parameters = {{"mu_static", mu_s}, {"mu_dynamic", mu_d}, {"v_c_m_s", v_c}};
    s.mapping = fmt::format(
        "a fall of τ/σ by {:.4g} above γ̇_c = {:.4g} 1/s → μ_s = the material's μ = {:g}, μ_d = μ_s − Δ / (∂(τ/σ)/∂μ) = "
        "{:.4g} with ∂(τ/σ)/∂μ = {:g} [unverified: dense 2D disks, catalogue B6], v_c = c_v γ̇_c d = {:.4g} m/s with "
        "the slip speed c_v γ̇ d, c_v = {:g} [unverified] (catalogue A3); the curve-level law falls as exp(−x²), the "
        "part's as exp(−v/v_c)",
        drop, gamma_c, mu_s, mu_d, ratio_per_contact_friction, v_c, slip_speed_per_gamma_dot_d);
    s.set = [mu_s, mu_d, v_c](sim::SimulationConfig& c) {
      c.material.extra_parts.push_back("friction_rate");
      c.material.friction = mu_d;
      c.material.friction_mu_static = mu_s;
      c.material.friction_v_c_m_s = v_c;
    };
    return s;
  }
  if (effect == "grain_softening") {
    const double drop = parameter(d, "friction_drop"), threshold = parameter(d, "moisture_threshold_pct");
    // Gordon-Taylor solved for k so that T_g(X*) is the grains' temperature (catalogue A5).
    const double ww = threshold / 100, ws = 1 - ww, T = m.softening_temperature_K;
    const double k = ws * (m.tg_solid_K - T) / (ww * (T - m.tg_water_K));
    // The candidate's fixed width of 0.5 % moisture, as a width in temperature: |dT_g/dw| × 0.005.
    auto tg = [&](double w) { return ((1 - w) * m.tg_solid_K + k * w * m.tg_water_K) / ((1 - w) + k * w); };
    const double width_K = std::abs(tg(ww + 0.0025) - tg(ww - 0.0025));
    const double ratio = std::clamp(1 - drop / (ratio_per_contact_friction * m.friction), 0.05, 1.0);
    PartSetting s;
    s.part = "softening";
    s.parameters = {{"gordon_taylor_k", k}, {"softening_width_K", width_K}, {"friction_ratio_rubbery", ratio}};
    s.mapping = fmt::format(
        "threshold X* = {:.4g} % → Gordon-Taylor k = w_s (T_g,s − T) / (w_w (T − T_g,w)) = {:.4g} so that T_g(X*) = T "
        "= "
        "{:g} K (catalogue A5); the candidate's width of 0.5 % moisture → a_T = {:.3g} K; a drop of τ/σ by {:.4g} → "
        "friction ratio μ_r/μ_g = 1 − Δ / (∂(τ/σ)/∂μ · μ) = {:.3g} with ∂(τ/σ)/∂μ = {:g} [unverified]; the stiffness "
        "ratio stays the material's ({:g})",
        threshold, k, T, width_K, drop, ratio, ratio_per_contact_friction, m.stiffness_ratio_rubbery);
    s.set = [k, width_K, ratio](sim::SimulationConfig& c) {
      c.material.extra_parts.push_back("softening");
      c.material.gordon_taylor_k = k;
      c.material.softening_width_K = width_K;
      c.material.friction_ratio_rubbery = ratio;
    };
    return s;
  }
  return std::nullopt;
}

// The named effects that part_for() maps onto a DEM contact part.
constexpr std::array<std::string_view, 4> effects_with_a_part = {"capillary_cohesion", "bridge_lubrication",
                                                                 "rate_dependent_friction", "grain_softening"};

bool has_part(const std::string& effect) {
  return std::find(effects_with_a_part.begin(), effects_with_a_part.end(), effect) != effects_with_a_part.end();
}

std::string why_no_part(const std::string& effect) {
  if (effect == "rolling_resistance")
    return "rolling_resistance has DEM parts (rolling_eq16, rolling_a, rolling_c), but the diagnosis cannot fit it (it "
           "shows in the bed height, not in τ/σ): there is no fitted parameter to map";
  return effect +
         " is not particle-scale physics: the DEM has no contact part for it (DEM counterparts exist for "
         "capillary_cohesion, bridge_lubrication, rate_dependent_friction and grain_softening)";
}

}  // namespace

DemFit fit_dem_to_visits(const reduction::VisitTable& visits, const std::vector<double>& s,
                         const std::vector<char>& used, double visit_scatter_sd) {
  // Weighted least squares of y = a + b s with the prior N(1, 0.3²) on b: the diagnosis's
  // calibration (diagnose/model.hpp) without its fill blocks, a closed 2 × 2 solve.
  const double prior_w = 1.0 / (0.3 * 0.3);
  double sw = 0, ss = 0, sss = 0, sy = 0, ssy = 0;
  const auto n = visits.visits.size();
  auto use = [&](std::size_t i) { return used.empty() || used[i]; };
  for (std::size_t i = 0; i < n; ++i) {
    if (!use(i)) continue;
    const double se = std::max(visits.visits[i].ratio_se, 1e-5);
    const double w = 1.0 / (se * se + visit_scatter_sd * visit_scatter_sd);
    const double y = visits.visits[i].ratio;
    sw += w, ss += w * s[i], sss += w * s[i] * s[i], sy += w * y, ssy += w * s[i] * y;
  }
  const double a11 = sw, a12 = ss, a22 = sss + prior_w, r1 = sy, r2 = ssy + prior_w;
  const double det = a11 * a22 - a12 * a12;
  DemFit f;
  f.level = (r1 * a22 - a12 * r2) / det;
  f.scale = (a11 * r2 - a12 * r1) / det;
  f.fitted.resize(n);
  double mean = 0, count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    f.fitted[i] = f.level + f.scale * s[i];
    if (use(i)) mean += visits.visits[i].ratio, ++count;
  }
  mean /= count;
  double res = 0, tot = 0, raw = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use(i)) continue;
    const double y = visits.visits[i].ratio;
    res += (y - f.fitted[i]) * (y - f.fitted[i]);
    tot += (y - mean) * (y - mean);
    raw += (y - s[i]) * (y - s[i]);
  }
  f.rmse = std::sqrt(res / count);
  f.r_squared = tot > 0 ? 1 - res / tot : 0;
  f.rmse_raw = std::sqrt(raw / count);
  return f;
}

DemConfirmation confirm_with_dem(const diagnose::Diagnosis& d, const reduction::VisitTable& visits,
                                 const DemRequest& base, store::Store* db,
                                 const std::function<void(const std::string&)>& say) {
  DemConfirmation out;
  if (d.effects.empty()) {
    out.why_not = "nothing was named: there is no effect to confirm";
    out.text = "DEM confirmation: " + out.why_not + ".";
    return out;
  }
  // With two named effects (a forward-selected second term), the first that the DEM has a part for
  // is confirmed: dilatancy beside capillary cohesion is the bed's response, not a contact law.
  const auto first_with_part = std::find_if(d.effects.begin(), d.effects.end(), has_part);
  out.effect = first_with_part != d.effects.end() ? *first_with_part : d.effects.front();
  if (!has_part(out.effect)) {
    out.why_not = why_no_part(out.effect);
    out.text = "DEM confirmation: " + out.why_not + ".";
    return out;
  }
  sim::SimulationConfig material;
  sim::apply_material_file(base.material_file, material);
  out.levels = levels_of(visits);
  const double visit_scatter_sd =
      d.baseline.contains("calibration") ? d.baseline["calibration"].value("visit_scatter_sd", 0.01) : 0.01;

  auto request_at = [&](const DemLevel& level, std::function<void(sim::SimulationConfig&)> part) {
    DemRequest r = base;
    r.sigma_Pa = level.sigma_Pa;
    r.rate_low_per_s = level.rate_low_per_s;
    r.rate_high_per_s = level.rate_high_per_s;
    const auto moisture = level.moisture_pct;
    r.adjust = [moisture, part](sim::SimulationConfig& c) {
      if (moisture) c.material.moisture_pct = *moisture;
      if (part) part(c);
    };
    return r;
  };
  // The plain DEM at every condition first: the mappings read its τ/σ, φ and Z.
  std::vector<nlohmann::json> plain;
  for (const auto& level : out.levels) {
    plain.push_back(dem_curve_json(request_at(level, {}), db, say));
    out.curve_sources.push_back(plain.back()["cache"]["source"].get<std::string>());
  }
  const PlainStrip strip{mean_over_points(plain, "ratio"), mean_over_points(plain, "solid_fraction"),
                         mean_over_points(plain, "coordination")};
  auto setting = part_for(d, out.effect, material, strip, std::nullopt);
  if (!setting) {
    out.why_not = why_no_part(out.effect);
    out.text = "DEM confirmation: " + out.why_not + ".";
    return out;
  }
  out.part = setting->part;

  auto level_of_visit = [&](std::size_t i) {
    for (std::size_t k = 0; k < out.levels.size(); ++k) {
      const auto& logs = out.levels[k].logs;
      if (std::find(logs.begin(), logs.end(), visits.visits[i].log_index) != logs.end()) return k;
    }
    return std::size_t{0};
  };
  auto per_visit = [&](const std::vector<nlohmann::json>& curves) {
    std::vector<double> s(visits.visits.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto k = level_of_visit(i);
      const auto& v = visits.visits[i];
      s[i] = ratio_at(curves[k], v.stresses.gamma_dot_per_s * std::sqrt(out.levels[k].sigma_Pa / v.stresses.sigma_Pa));
    }
    return s;
  };
  auto run_part = [&](const PartSetting& s) {
    std::vector<nlohmann::json> curves;
    for (const auto& level : out.levels) curves.push_back(dem_curve_json(request_at(level, s.set), db, say));
    return curves;
  };

  std::vector<nlohmann::json> with_part = run_part(*setting);
  out.simulated_before = per_visit(plain);
  out.before = fit_dem_to_visits(visits, out.simulated_before, d.visit_used, visit_scatter_sd);
  std::string refinement;
  if (out.effect == "capillary_cohesion") {
    // One secant step on the DEM itself: the cohesion the strip shows with the part, c_DEM = the
    // mean of (τ/σ_on − τ/σ_off) σ over its points, against the fitted c; Γ is rescaled by their
    // ratio (the bridge force, hence c, is linear in Γ) and the DEM run once more.
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < out.levels.size(); ++k)
      for (std::size_t p = 0; p < with_part[k]["points"].size(); ++p) {
        const auto& on = with_part[k]["points"][p];
        sum += (on["ratio"].get<double>() - ratio_at(plain[k], on["gamma_dot_per_s"].get<double>())) *
               on["sigma_Pa"].get<double>();
        ++n;
      }
    const double c_dem = sum / n, c_fit = parameter(d, "cohesion_Pa");
    const auto first = fit_dem_to_visits(visits, per_visit(with_part), d.visit_used, visit_scatter_sd);
    const double gamma_first = setting->parameters["surface_tension_N_m"].get<double>();
    if (c_dem > 0 && std::abs(c_dem / c_fit - 1) > refine_beyond) {
      setting = part_for(d, out.effect, material, strip, gamma_first * c_fit / c_dem);
      with_part = run_part(*setting);
      refinement = fmt::format(
          " Γ = {:.4g} N/m gave the strip a cohesion of {:.4g} Pa (the mean of Δ(τ/σ)·σ over its points) against the "
          "fitted {:.4g} Pa (RMSE {:.4f} with it): Γ was scaled by {:.3f} and the DEM run again.",
          gamma_first, c_dem, c_fit, first.rmse, c_fit / c_dem);
      out.parameters["first_pass"] = {{"surface_tension_N_m", gamma_first},
                                      {"cohesion_dem_Pa", c_dem},
                                      {"rmse_after", first.rmse},
                                      {"r_squared_after", first.r_squared}};
    } else {
      out.parameters["first_pass"] = {{"surface_tension_N_m", gamma_first}, {"cohesion_dem_Pa", c_dem}};
    }
  }
  for (const auto& [key, value] : setting->parameters.items()) out.parameters[key] = value;
  out.mapping = setting->mapping;
  for (const auto& c : with_part) out.curve_sources.push_back(c["cache"]["source"].get<std::string>());
  out.simulated_after = per_visit(with_part);
  out.after = fit_dem_to_visits(visits, out.simulated_after, d.visit_used, visit_scatter_sd);
  out.curve_level_rmse_after = d.fit_after.rmse;  // like the confirmation's own fits, without fill offsets
  const double gap = out.before.rmse - out.curve_level_rmse_after;
  out.gap_closed = gap > 1e-9 ? (out.before.rmse - out.after.rmse) / gap : std::numeric_limits<double>::quiet_NaN();
  const bool rmse_halved = out.after.rmse <= reproduces_rmse_share * out.before.rmse;
  out.reproduces = std::isfinite(out.gap_closed) && out.gap_closed >= reproduces_fraction && rmse_halved;

  std::string conditions;
  for (const auto& l : out.levels)
    conditions += fmt::format("{}{:.0f} Pa{}", conditions.empty() ? "" : ", ", l.sigma_Pa,
                              l.moisture_pct ? fmt::format(" at {:g} % moisture", *l.moisture_pct) : "");
  out.text = fmt::format(
      "DEM confirmation: {} is {} in the DEM. Mapping: {}.{} The DEM was run with the part and without it at {} "
      "(the recordings' conditions, {} rates each) and calibrated as the diagnosis calibrates its simulation (one "
      "level, one scale). Without the part it gives RMSE {:.4f} (R² {:.3f}), with it {:.4f} (R² {:.3f}), against "
      "{:.4f} for the curve-level model: ",
      out.effect, out.part, out.mapping, refinement, conditions, base.rates, out.before.rmse, out.before.r_squared,
      out.after.rmse, out.after.r_squared, out.curve_level_rmse_after);
  if (!std::isfinite(out.gap_closed))
    out.text +=
        "the plain DEM already meets the recording as well as the curve-level model, there is nothing to close.";
  else if (out.reproduces)
    out.text += fmt::format("the part closes {:.0f} % of the gap. The DEM with {} reproduces the recording.",
                            100 * out.gap_closed, out.part);
  else if (out.gap_closed >= reproduces_fraction)
    out.text += fmt::format(
        "the part closes {:.0f} % of the gap, but the DEM's RMSE falls by only {:.0f} % (it must at least halve). "
        "The DEM with {} at these parameters does NOT reproduce the recording: the curve-level law itself fits "
        "poorly, so closing the gap to it confirms little.",
        100 * out.gap_closed, 100 * (1 - out.after.rmse / out.before.rmse), out.part);
  else
    out.text += fmt::format(
        "the part closes only {:.0f} % of the gap. The DEM with {} at these parameters does NOT "
        "reproduce the recording: the curve-level law fits, the mechanism as mapped does not.",
        100 * out.gap_closed, out.part);
  return out;
}

nlohmann::json to_json(const DemConfirmation& c) {
  nlohmann::json j;
  j["effect"] = c.effect;
  j["part"] = c.part.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.part);
  if (c.part.empty()) {
    j["why_not"] = c.why_not;
    j["text"] = c.text;
    return j;
  }
  j["parameters"] = c.parameters;
  j["mapping"] = c.mapping;
  j["rmse_before"] = c.before.rmse;
  j["rmse_after"] = c.after.rmse;
  j["r_squared_before"] = c.before.r_squared;
  j["r_squared_after"] = c.after.r_squared;
  j["rmse_raw_before"] = c.before.rmse_raw;
  j["rmse_raw_after"] = c.after.rmse_raw;
  j["calibration_before"] = {{"level", c.before.level}, {"scale", c.before.scale}};
  j["calibration_after"] = {{"level", c.after.level}, {"scale", c.after.scale}};
  j["curve_level_rmse_after"] = c.curve_level_rmse_after;
  j["gap_closed"] = std::isfinite(c.gap_closed) ? nlohmann::json(c.gap_closed) : nlohmann::json(nullptr);
  j["reproduces"] = c.reproduces;
  j["levels"] = nlohmann::json::array();
  for (const auto& l : c.levels)
    j["levels"].push_back({{"sigma_Pa", l.sigma_Pa},
                           {"moisture_pct", l.moisture_pct ? nlohmann::json(*l.moisture_pct) : nlohmann::json(nullptr)},
                           {"logs", l.logs},
                           {"rate_low_per_s", l.rate_low_per_s},
                           {"rate_high_per_s", l.rate_high_per_s}});
  j["curves"] = c.curve_sources;
  j["text"] = c.text;
  return j;
}

}  // namespace rheo::app
