#include "prove/case.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <tuple>

#include "forcelog/write.hpp"
#include "prove/random.hpp"
#include "prove/recording.hpp"
#include "reduction/equations.hpp"
#include "reduction/reduce.hpp"

namespace rheo::prove {
namespace {

const std::vector<double> sweep_rpm = {5, 10, 20, 40, 75, 125, 200, 300};
constexpr double reference_rpm = 40;

std::vector<double> up_down(bool with_reference) {
  std::vector<double> s;
  if (with_reference) s.push_back(reference_rpm);
  s.insert(s.end(), sweep_rpm.begin(), sweep_rpm.end());
  if (with_reference) s.push_back(reference_rpm);
  for (auto it = sweep_rpm.rbegin() + 1; it != sweep_rpm.rend(); ++it) s.push_back(*it);
  if (with_reference) s.push_back(reference_rpm);
  return s;
}

struct Design {
  std::string name;
  std::string text;
  std::vector<LogDesign> logs;
};

LogDesign base_log() {
  LogDesign d;
  d.speeds_rpm = sweep_rpm;
  d.tare_speeds_rpm = sweep_rpm;
  return d;
}

// One log of a series design: two fills at a load on the plate and a bed height.
LogDesign series_log(double added_load_N, double bed_height_mm = 3) {
  LogDesign d = base_log();
  d.added_load_N = added_load_N;
  d.bed_height_mm = bed_height_mm;
  d.repetitions = 2;
  return d;
}

Design design_of(const std::string& name) {
  Design d{name, "", {}};
  const std::vector<double> first_last = {sweep_rpm.front(), sweep_rpm.back()};
  if (name == "standard" || name == "standard_tare_first_last") {
    auto l = base_log();
    if (name == "standard_tare_first_last") l.tare_speeds_rpm = first_last;
    d.logs = {l};
    d.text = "one log at 14 % moisture, plate only (σ ≈ 7.6 kPa), δ = 3 mm, 8 speeds up, 3 fills, tare " +
             std::string(name == "standard" ? "at every speed" : "at the first and last speeds only");
  } else if (name == "single_rep_up") {
    auto l = base_log();
    l.repetitions = 1;
    l.moisture_after = false;
    d.logs = {l};
    d.text = "one log, one fill, 8 speeds up once, tare at every speed, moisture not measured after the run";
  } else if (name == "sigma_series") {
    for (double load : {0.0, 12.0, 30.0}) d.logs.push_back(series_log(load));
    d.text =
        "σ series: three logs with 0, 12 and 30 N added on the plate (σ ≈ 7.6, 13.3, 22 kPa), 14 % moisture, "
        "δ = 3 mm, 8 speeds up, 2 fills each, tare at every speed";
  } else if (name == "sigma_series_current") {
    for (double load : {0.0, 30.0}) {
      auto l = series_log(load);
      l.current_channel = true;
      d.logs.push_back(l);
    }
    d.text =
        "two logs with 0 and 30 N added (σ ≈ 7.6, 22 kPa), inverter current recorded, δ = 3 mm, 8 speeds up, "
        "2 fills each";
  } else if (name == "sigma_series_two_heights") {
    for (double height : {3.0, 5.0})
      for (double load : {0.0, 30.0}) d.logs.push_back(series_log(load, height));
    d.text =
        "σ series at two bed heights: four logs, 0 and 30 N added (σ ≈ 7.6, 22 kPa) at δ = 3 and 5 mm, 14 % "
        "moisture, 8 speeds up, 2 fills each, tare at every speed";
  } else if (name == "two_heights" || name == "two_heights_tare_first_last") {
    for (double height : {3.0, 5.0}) {
      auto l = series_log(0, height);
      if (name == "two_heights_tare_first_last") l.tare_speeds_rpm = first_last;
      d.logs.push_back(l);
    }
    d.text = "two bed heights, δ = 3 and 5 mm, plate only, 14 % moisture, 8 speeds up, 2 fills each, tare " +
             std::string(name == "two_heights" ? "at every speed" : "at the first and last speeds only");
  } else if (name == "moisture_series") {
    for (double x : {11.0, 14.0, 17.0}) {
      auto l = base_log();
      l.moisture_pct = x;
      l.repetitions = 2;
      l.temp_channel = true;
      d.logs.push_back(l);
    }
    d.text =
        "moisture series: 11, 14 and 17 % at the plate only, δ = 3 mm, bed thermocouple, 8 speeds up, 2 fills each";
  } else if (name == "drift_check") {
    auto l = base_log();
    l.speeds_rpm = up_down(true);
    d.logs = {l};
    d.text =
        "one log, up-down sweep with the 40 rpm reference speed repeated at the start, the top and the end, 3 fills, "
        "tare at every speed, moisture measured after the run";
  } else if (name == "heating_check") {
    auto l = base_log();
    l.speeds_rpm = up_down(true);
    l.repetitions = 2;
    l.temp_channel = true;
    d.logs = {l};
    d.text = "one log with a bed thermocouple, up-down sweep with the 40 rpm reference repeated, 2 fills";
  } else {
    throw std::invalid_argument("unknown design '" + name + "'");
  }
  return d;
}

using Strings = std::vector<std::string>;

}  // namespace

const std::vector<std::string>& design_names() {
  static const std::vector<std::string> names = {"standard",
                                                 "standard_tare_first_last",
                                                 "single_rep_up",
                                                 "sigma_series",
                                                 "sigma_series_current",
                                                 "sigma_series_two_heights",
                                                 "two_heights",
                                                 "two_heights_tare_first_last",
                                                 "moisture_series",
                                                 "drift_check",
                                                 "heating_check"};
  return names;
}

const std::vector<EffectInfo>& effect_catalogue() {
  static const std::vector<EffectInfo> catalogue = {
      {"capillary_cohesion", "cohesion_Pa", "Pa", 15, 900, "sigma_series", "standard",
       Strings{"capillary_cohesion", "cohesive_rheology", "rate_dependent_friction", "seal_friction"},
       "Willett bridge force at the free water (X above the GAB monolayer), Rumpf cohesion c, τ = c + μσ; "
       "formation-limited above γ̇* = k_t/τ_f in half the cases"},
      {"bridge_lubrication", "eta_Pa_s", "Pa s", 3e-4, 3e-2, "sigma_series", "standard",
       Strings{"bridge_lubrication", "inertial_rheology", "rate_dependent_friction"},
       "viscous excess of Boyer's μ(J), J = η γ̇/σ"},
      // A σ series alone does not separate it: with a tare at every speed the seal's load part,
      // k σ (1 + 2 e^{−(n/n_S)²}), is a σ-free Stribeck step in n, and at one bed height n ∝ γ̇
      // (catalogue C12: "no σ series can tell it from internal friction"); two heights part n
      // from γ̇, the two loads part friction from cohesion.
      {"rate_dependent_friction", "friction_drop", "1", 0.01, 0.3, "sigma_series_two_heights", "standard",
       Strings{"rate_dependent_friction", "capillary_cohesion", "wall_slip", "frictional_heating"},
       "contact friction μ∞ + (μ0−μ∞)/(1+(v/v_c)^m) in v = c_v γ̇ d, half of it in the bulk; stick-slip noise below "
       "v_c"},
      {"rolling_resistance", "mu_r", "1", 0.005, 0.15, "standard", "standard",
       Strings{"rolling_resistance", "seal_friction"},
       "rate-independent rise of τ/σ ≈ μ_r and a looser sheared bed: a level change the calibration absorbs"},
      {"grain_softening", "soft_friction_drop", "1", 0.02, 0.3, "moisture_series", "standard",
       Strings{"grain_softening", "frictional_heating", "moisture_loss"},
       "Gordon–Taylor Tg(X) of gluten and a Fermi drop of contact friction as T passes Tg(X)"},
      {"inertial_rheology", "mu2_minus_mus", "1", 0.05, 0.6, "sigma_series", "standard",
       Strings{"inertial_rheology", "bridge_lubrication", "rate_dependent_friction"},
       "Jop's μ(I) rise (μ2−μs)/(1+I0/I) missing from the DEM"},
      {"cohesive_rheology", "cohesion_Pa", "Pa", 15, 900, "sigma_series", "standard",
       Strings{"cohesive_rheology", "capillary_cohesion", "rate_dependent_friction"},
       "cohesion c/σ fading with the inertial number, 1/(1+(I/I_c)²)"},
      {"shear_localisation", "band_width_mm", "mm", 1.0, 2.8, "two_heights", "standard",
       Strings{"shear_localisation", "wall_slip", "motor_slip", "radial_rate_variation"},
       "a shear band of width w_b < δ: the true rate is γ̇ δ/w_b"},
      {"dilatancy", "dphi_dI", "1", 0.05, 0.6, "sigma_series", "", Strings{"dilatancy"},
       "φ(I) = φ_DEM − Δφ I beyond the DEM's own, δ ∝ 1/φ; LVDT transients over a strain γ_c with Taylor's dilatancy "
       "stress"},
      {"motor_slip", "slip_rpm_per_N", "rpm/N", 0.03, 1.0, "sigma_series_current", "standard",
       Strings{"motor_slip", "shear_localisation", "wall_slip"},
       "uncompensated slip: the cell turns slower by k F_t while n_rpm keeps the setpoint; current ∝ torque"},
      {"seal_friction", "seal_load_N_per_kPa", "N/kPa", 0.002, 0.03, "two_heights_tare_first_last",
       "standard_tare_first_last",
       Strings{"seal_friction", "rate_dependent_friction", "centrifugal_vibration", "motor_slip", "wall_slip"},
       "seal friction with a powder-pressure part (missed by the lifted tare) and a Stribeck speed part"},
      // The catalogue's identifiability key puts C13 in two rows: "follows n, not δ" with B9, C11,
      // C12 and C16 (two heights part that group from the bulk's rheology, not its members from
      // each other), and, by its clogging, "time or strain" with C15, C17 and C18 (parted by
      // up-down sweeps and repeated reference speeds, which two_heights lacks). Its look-alikes
      // are both rows; the search decides at each case's size which of them can mimic it.
      {"wall_slip", "mu_w_deficit", "1", 0.01, 0.25, "two_heights", "standard",
       Strings{"wall_slip", "shear_localisation", "rate_dependent_friction", "motor_slip", "seal_friction",
               "centrifugal_vibration", "load_cell_drift", "moisture_loss", "frictional_heating"},
       "τ capped at μ_w σ at the sandpaper, μ_w clogging down with time; slip noise"},
      {"radial_rate_variation", "gap_taper_mm", "mm", 0.03, 0.8, "two_heights", "standard",
       Strings{"radial_rate_variation", "shear_localisation", "motor_slip"},
       "torque = 2π∫τ(ωr/δ(r)) r² dr over R_i..R_o with the gap tapering outward; never identifiable here"},
      {"load_cell_drift", "drift_N_per_h", "N/h", 0.01, 0.5, "drift_check", "single_rep_up",
       Strings{"load_cell_drift", "moisture_loss", "frictional_heating", "seal_friction", "wall_slip"},
       "zero drift of both load cells: trend plus random walk"},
      {"centrifugal_vibration", "weakening_at_300rpm", "1", 0.003, 0.08, "two_heights", "standard",
       Strings{"centrifugal_vibration", "rate_dependent_friction", "seal_friction", "wall_slip"},
       "friction weakened ∝ n² (vibration intensity), extra F_t variance ∝ n²"},
      {"moisture_loss", "drying_rate_per_s", "1/s", 1e-5, 3e-4, "drift_check", "single_rep_up",
       Strings{"moisture_loss", "load_cell_drift", "frictional_heating", "wall_slip"},
       "Lewis drying dX/dt = −k(X − X_e) (Arrhenius in T), τ/σ through its moisture dependence; moisture_after_pct"},
      {"frictional_heating", "dratio_dT_per_K", "1/K", 5e-4, 1e-2, "heating_check", "single_rep_up",
       Strings{"frictional_heating", "moisture_loss", "load_cell_drift", "grain_softening", "wall_slip"},
       "C dT/dt = τ A π d n − h(T − T_amb) (temp_c channel) and τ/σ falling with T"},
  };
  return catalogue;
}

const EffectInfo& effect_info(const std::string& id) {
  for (const auto& e : effect_catalogue())
    if (e.id == id) return e;
  throw std::invalid_argument("unknown effect id '" + id + "'");
}

namespace {

bool never_identifiable(const std::string& id) { return id == "rolling_resistance" || id == "radial_rate_variation"; }

// An effect is detectable when its footprint beyond calibration and fill levels, measured in
// units of the design's own visit noise, has λ = Σ(r/σ)² ≥ 25. An ideal observer who knew the
// effect's form would find it with 90 % power at a 1e-3 false-alarm rate from λ ≈ (3.09 + 1.28)²
// ≈ 19; a diagnosis must also choose the form among seventeen, so we ask for a little more [E].
// Below it, `none` is a right answer.
constexpr double detectable_noncentrality = 25;

struct Signal {
  double ratio = 0, ratio_raw = 0, delta_mm = 0;
  double noncentrality = 0;        // λ: the footprint's squared length in units of the visit noise (below)
  double noncentrality_delta = 0;  // the bed height's share of λ
};

// One visit of a log recorded twice (two recordings of the same design), met by setpoint,
// repetition and occurrence so that up and down legs and repeated reference speeds stay apart as
// a diagnosis sees them.
struct VisitPair {
  int fill = 0;           // log * 1000 + repetition
  long setpoint_key = 0;  // 10 × the setpoint (rpm)
  int occurrence = 0;     // how many visits of this fill at this setpoint came before
  double ratio_a = 0, ratio_b = 0, delta_a_mm = 0, delta_b_mm = 0;
  double gamma_a = 0, gamma_b = 0, sigma_a = 0, sigma_b = 0;  // each visit's γ̇ (1/s) and σ_n (Pa)
  double t_a_s = 0, tare_t_a_s = 0;                           // recording a: the steady window's centre and its tare's
};

// Each log of a design recorded and reduced as a diagnosis reduces it (a segment that never
// settles is no footprint).
std::vector<reduction::LogReduction> reduce_design(const std::vector<LogDesign>& logs, const Hidden& hidden,
                                                   const Calibration& cal, const BedCurve& curve,
                                                   const profile::RigProfile& rig, std::uint64_t seed,
                                                   const LogRecordingOptions& recording) {
  reduction::ReduceOptions options;
  options.skip_unsteady = true;
  std::vector<reduction::LogReduction> out;
  for (std::size_t k = 0; k < logs.size(); ++k)
    out.push_back(reduction::reduce_log(
        record_log(logs[k], hidden, cal, curve, rig, splitmix64(seed + 1 + k), recording).log, rig, options));
  return out;
}

// The visits of two reductions of one design, met by fill, setpoint and occurrence.
std::vector<VisitPair> pair_visits(const std::vector<reduction::LogReduction>& a,
                                   const std::vector<reduction::LogReduction>& b) {
  using Key = std::tuple<int, long, int>;
  auto keys = [](const reduction::LogReduction& r) {
    std::map<Key, std::size_t> at;
    std::map<std::pair<int, long>, int> seen;
    for (std::size_t i = 0; i < r.repetitions.size(); ++i) {
      const std::pair<int, long> sp{r.repetitions[i].rep, std::lround(10 * r.repetitions[i].setpoint_rpm)};
      at[{sp.first, sp.second, seen[sp]++}] = i;
    }
    return at;
  };
  std::vector<VisitPair> pairs;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) {
    const auto& ra = a[k];
    const auto& rb = b[k];
    const auto kb = keys(rb);
    for (const auto& [key, i] : keys(ra)) {
      const auto it = kb.find(key);
      if (it == kb.end()) continue;
      const auto& va = ra.repetitions[i];
      const auto& vb = rb.repetitions[it->second];
      pairs.push_back({static_cast<int>(k) * 1000 + va.rep, std::get<1>(key), std::get<2>(key), va.ratio, vb.ratio,
                       ra.segments[va.segment_index].delta_mm.mean, rb.segments[vb.segment_index].delta_mm.mean,
                       va.stresses.gamma_dot_per_s, vb.stresses.gamma_dot_per_s, va.stresses.sigma_Pa,
                       vb.stresses.sigma_Pa,
                       0.5 * (ra.segments[va.segment_index].steady_begin_s + ra.segments[va.segment_index].t_end_s),
                       va.tare.t_mid_s});
    }
  }
  return pairs;
}

// Residuals of y after least squares on one level per fill and, when given, a common slope on x:
// what no calibration (a level per curve, a scale) and no fill offset can take up.
std::vector<double> beyond_fills(const std::vector<VisitPair>& pairs, const std::vector<double>& y,
                                 const std::vector<double>* x) {
  std::map<int, int> column;
  for (const auto& p : pairs) column.emplace(p.fill, static_cast<int>(column.size()));
  const auto n = static_cast<Eigen::Index>(pairs.size());
  const auto m = static_cast<Eigen::Index>(column.size() + (x ? 1 : 0));
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, m);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    A(i, column.at(pairs[static_cast<std::size_t>(i)].fill)) = 1;
    if (x) A(i, m - 1) = (*x)[static_cast<std::size_t>(i)];
    b(i) = y[static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd r = b - A * A.colPivHouseholderQr().solve(b);
  return {r.data(), r.data() + r.size()};
}

// The visit noise of a design: two noisy recordings without any effect (different seeds, so
// different fills, noise and outliers), their differences beyond the fill levels; a robust SD
// (median absolute deviation) over √2, so that the generator's occasional outlier visits do not set it.
struct VisitNoise {
  double ratio = 0, delta_mm = 0;
};

VisitNoise visit_noise(const std::vector<LogDesign>& logs, const Calibration& cal, const BedCurve& curve,
                       const profile::RigProfile& rig, std::uint64_t seed) {
  const auto pairs = pair_visits(reduce_design(logs, Hidden{}, cal, curve, rig, splitmix64(seed ^ 0x5eed1), {}),
                                 reduce_design(logs, Hidden{}, cal, curve, rig, splitmix64(seed ^ 0x5eed2), {}));
  std::vector<double> dr, dd;
  for (const auto& p : pairs) dr.push_back(p.ratio_a - p.ratio_b), dd.push_back(p.delta_a_mm - p.delta_b_mm);
  auto robust_sd = [&](const std::vector<double>& d) {
    auto r = beyond_fills(pairs, d, nullptr);
    for (auto& v : r) v = std::abs(v);
    if (r.empty()) return 0.0;
    std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2), r.end());
    return 1.4826 * r[r.size() / 2] / std::sqrt(2.0);
  };
  return {robust_sd(dr), robust_sd(dd)};
}

// The no-effect τ/σ read at the with-effect visit's own rate and load: what a diagnosis predicts
// there, since Eq. 4 takes the measured bed height and Eq. 1 the measured load (an effect that
// lifts the bed slows γ̇ at a setpoint, and that alone is no footprint). The no-effect visit at
// the same setpoint, moved along the calibrated curve from its rate to the other's.
std::vector<double> without_at_own_rate(const std::vector<VisitPair>& pairs, const Calibration& cal,
                                        const BedCurve& curve) {
  const MaterialConstants m;
  std::vector<double> out;
  for (const auto& p : pairs) {
    auto plain = [&](double gamma_dot, double sigma_Pa) {
      return bed_ratio(Hidden{}, cal, curve, m, gamma_dot, sigma_Pa, 14, m.ambient_C, 14);
    };
    out.push_back(p.ratio_b + plain(p.gamma_a, p.sigma_a) - plain(p.gamma_b, p.sigma_b));
  }
  return out;
}

// What the calibration and the fills take up, recorded visit by visit. The calibration's offset a
// and gain b are of the bed's τ/σ (ratio = b · curve + a), so they pass through the cell's
// settling lag as every level of the bed does: at the first speed of a fill the force is still
// settling inside the steady window, and short of a higher level by more. A column of ones for
// the offset left that shortfall to any effect that raises the level and called it footprint.
// Likewise the bed height: a fill's dilation from rest scatters (LogRecordingOptions::
// dilation_scatter), and the first speed, still rising from the poured height, shows it, where a
// factor per fill takes up only the steady visits. Rolling resistance, a level and a looser sheared
// bed, was detectable by these two transients alone until 22 Dec 2026. Each response is a
// noise-free recording of the design with the one quantity moved a little, against one without,
// reduced and differenced per unit.
struct NuisanceResponse {
  struct Visit {
    double per_offset = 1, per_gain = 0;  // ∂(τ/σ)/∂a, ∂(τ/σ)/∂b
    double per_dilation = 1;              // ∂ln δ/∂(the fill's dilation)
  };
  std::map<std::tuple<int, long, int>, Visit> per_visit;
  // The design recorded noise-free without any effect: what every footprint of the case, and
  // every response above, is measured from (recorded once per case).
  std::vector<reduction::LogReduction> plain;
};

NuisanceResponse nuisance_response(const std::vector<LogDesign>& logs, const Calibration& cal, const BedCurve& curve,
                                   const profile::RigProfile& rig, std::uint64_t seed) {
  constexpr double d_offset = 0.02, d_gain = 0.05, d_dilation = 0.01;  // small, and far above rounding
  Calibration level = cal, scale = cal;
  level.offset += d_offset;
  scale.gain += d_gain;
  LogRecordingOptions dilated = noise_free_recording();
  dilated.dilation_shift = d_dilation;
  NuisanceResponse out;
  out.plain = reduce_design(logs, Hidden{}, cal, curve, rig, seed, noise_free_recording());
  auto visits = [&](const Calibration& moved, const LogRecordingOptions& options) {
    std::map<std::tuple<int, long, int>, VisitPair> by_key;
    for (const auto& p : pair_visits(reduce_design(logs, Hidden{}, moved, curve, rig, seed, options), out.plain))
      by_key[{p.fill, p.setpoint_key, p.occurrence}] = p;
    return by_key;
  };
  const auto by_level = visits(level, noise_free_recording()), by_scale = visits(scale, noise_free_recording());
  const auto by_dilation = visits(cal, dilated);
  for (const auto& [key, p] : by_level) {
    const auto s = by_scale.find(key);
    const auto d = by_dilation.find(key);
    if (s == by_scale.end() || d == by_dilation.end()) continue;
    out.per_visit[key] = {(p.ratio_a - p.ratio_b) / d_offset, (s->second.ratio_a - s->second.ratio_b) / d_gain,
                          std::log(d->second.delta_a_mm / d->second.delta_b_mm) / d_dilation};
  }
  return out;
}

// A random walk of both load cells' zeros (variance s² per second each, independent) as visit
// covariance: visit i reads the zero's increment W(t_i) − W(T_i) between its window and its tare,
// and two increments of a Brownian motion covary by s² times the signed overlap of their
// intervals. Through Eqs. 1 and 3 an F_t increment moves τ/σ by ∂(τ/σ)/∂F_t = k/σ, an F_n one by
// −(τ/σ)/(σ A).
void add_zero_walk(const std::vector<VisitPair>& pairs, const std::vector<double>& ratio,
                   const profile::RigProfile& rig, double walk_N2_per_s, Eigen::MatrixXd& cov) {
  const double k_Pa_per_N = reduction::shear_stress_Pa(rig.geometry, 1.0, 0.0);  // Eq. 3 per newton of F_t
  const double area_m2 = reduction::annulus_area_m2(rig.geometry);
  const auto n = static_cast<Eigen::Index>(pairs.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& a = pairs[static_cast<std::size_t>(i)];
    const double ka_t = k_Pa_per_N / a.sigma_a, ka_n = ratio[static_cast<std::size_t>(i)] / (a.sigma_a * area_m2);
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto& b = pairs[static_cast<std::size_t>(j)];
      const double lo = std::max(std::min(a.t_a_s, a.tare_t_a_s), std::min(b.t_a_s, b.tare_t_a_s));
      const double hi = std::min(std::max(a.t_a_s, a.tare_t_a_s), std::max(b.t_a_s, b.tare_t_a_s));
      if (hi <= lo) continue;
      const double orientation = ((a.t_a_s > a.tare_t_a_s) == (b.t_a_s > b.tare_t_a_s)) ? 1.0 : -1.0;
      const double kb_t = k_Pa_per_N / b.sigma_a, kb_n = ratio[static_cast<std::size_t>(j)] / (b.sigma_a * area_m2);
      cov(i, j) += orientation * walk_N2_per_s * (hi - lo) * (ka_t * kb_t + ka_n * kb_n);
    }
  }
}

// An effect's footprint on the reduced visits: each log recorded noise-free with and without it
// (same seed, same calibration), reduced, compared visit by visit. The drift's random walk is left
// out: a random part has no form a diagnosis could know in advance, and no fill predicts another's
// walk, so it counts as what it is to any law, one more correlated noise in Σ (`walk_N2_per_s`),
// while the recordings keep it.
struct Footprint {
  std::vector<VisitPair> pairs;
  std::vector<double> with, without;  // τ/σ with the effect; without it, read at the same rate and load
  std::vector<double> dratio, dlog_delta;
  double walk_N2_per_s = 0;
};

Footprint footprint_of(const std::vector<LogDesign>& logs, const Hidden& with_effect, const Calibration& cal,
                       const BedCurve& curve, const profile::RigProfile& rig, std::uint64_t seed,
                       const std::vector<reduction::LogReduction>& plain) {
  Hidden hidden = with_effect;
  hidden.drift_walk_N_per_sqrt_h = 0;
  Footprint f;
  f.walk_N2_per_s = with_effect.drift_walk_N_per_sqrt_h * with_effect.drift_walk_N_per_sqrt_h / 3600;
  f.pairs = pair_visits(reduce_design(logs, hidden, cal, curve, rig, seed, noise_free_recording()), plain);
  f.without = without_at_own_rate(f.pairs, cal, curve);
  for (std::size_t i = 0; i < f.pairs.size(); ++i) {
    const auto& p = f.pairs[i];
    f.with.push_back(p.ratio_a);
    f.dratio.push_back(p.ratio_a - f.without[i]);
    f.dlog_delta.push_back(std::log(p.delta_a_mm / p.delta_b_mm));
  }
  return f;
}

// λ of a footprint: its squared length in units of the visit noise beyond what calibration and
// the fills take up (`NuisanceResponse`), τ/σ and bed height together.
//
// τ/σ: the fills' offsets are not free but scatter by the generator's own fill SD (a bed is
// prepared anew each time, LogRecordingOptions::fill_scatter), so a difference between fills
// counts against that scatter: λ = rᵀΣ⁻¹r after generalised least squares on the calibration
// (an offset, a gain), Σ = σ_visit² I + τ_fill² (same fill) + the drift's walk.
// The bed height: each fill's level is a free factor (its own mass of powder, δ ∝ m/φ), so an
// effect that scales every visit of a fill alike (a looser packing at every rate) leaves nothing;
// each fill's dilation from rest scatters by the generator's SD about a mean that is free (how a
// lab pours is its own, and no simulation predicts the poured packing), and counts against it,
// Σ = σ_δ² I + s² c cᵀ within a fill (c: the visits' response to that fill's dilation, in mm).
struct Noncentrality {
  double total = 0, delta = 0;
};

Noncentrality noncentrality_of(const Footprint& f, const Calibration& cal, const profile::RigProfile& rig,
                               const VisitNoise& noise, const NuisanceResponse& nuisance) {
  const auto& pairs = f.pairs;
  const auto n = static_cast<Eigen::Index>(pairs.size());
  // A visit the moved recordings did not reduce (it settled in one and not the other) takes the
  // steady responses: one per unit offset, the curve per unit gain, a factor per unit dilation.
  auto response_at = [&](std::size_t i) {
    const auto& p = pairs[i];
    const auto it = nuisance.per_visit.find({p.fill, p.setpoint_key, p.occurrence});
    if (it != nuisance.per_visit.end()) return it->second;
    return NuisanceResponse::Visit{1.0, (f.without[i] - cal.offset) / cal.gain, 1.0};
  };
  auto whitened_residual = [](const Eigen::MatrixXd& cov, const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
    const Eigen::LLT<Eigen::MatrixXd> llt(cov);
    const Eigen::MatrixXd wx = llt.matrixL().solve(X);
    const Eigen::VectorXd wy = llt.matrixL().solve(y);
    return (wy - wx * wx.colPivHouseholderQr().solve(wy)).squaredNorm();
  };
  auto same_fill = [&](Eigen::Index i, Eigen::Index j) {
    return pairs[static_cast<std::size_t>(i)].fill == pairs[static_cast<std::size_t>(j)].fill;
  };
  Noncentrality out;
  if (n == 0) return out;
  if (noise.delta_mm > 0) {
    std::map<int, Eigen::Index> column;
    for (const auto& p : pairs) column.emplace(p.fill, static_cast<Eigen::Index>(column.size()));
    const double s_dilation = LogRecordingOptions{}.dilation_scatter;
    const auto fills = static_cast<Eigen::Index>(column.size());
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(n, fills + 1);
    Eigen::VectorXd y(n), c(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      X(i, column.at(pairs[k].fill)) = pairs[k].delta_b_mm;
      y(i) = f.dlog_delta[k] * pairs[k].delta_b_mm;
      c(i) = response_at(k).per_dilation * pairs[k].delta_b_mm;
      X(i, fills) = c(i);  // the mean dilation from rest: the lab's pour, which no simulation predicts
    }
    Eigen::MatrixXd cov = Eigen::MatrixXd::Identity(n, n) * (noise.delta_mm * noise.delta_mm);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        if (same_fill(i, j)) cov(i, j) += s_dilation * s_dilation * c(i) * c(j);
    out.delta = whitened_residual(cov, X, y);
  }
  double ratio = 0;
  if (noise.ratio > 0) {
    double mean_ratio = 0;
    for (double x : f.without) mean_ratio += x / static_cast<double>(f.without.size());
    const double tau = LogRecordingOptions{}.fill_scatter * mean_ratio;
    Eigen::MatrixXd cov = Eigen::MatrixXd::Identity(n, n) * (noise.ratio * noise.ratio);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        if (same_fill(i, j)) cov(i, j) += tau * tau;
    if (f.walk_N2_per_s > 0) add_zero_walk(pairs, f.without, rig, f.walk_N2_per_s, cov);
    Eigen::MatrixXd X(n, 2);
    Eigen::VectorXd y(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto v = response_at(static_cast<std::size_t>(i));
      X(i, 0) = v.per_offset;
      X(i, 1) = v.per_gain;
      y(i) = f.dratio[static_cast<std::size_t>(i)];
    }
    ratio = whitened_residual(cov, X, y);
  }
  out.total = ratio + out.delta;
  return out;
}

// The footprint's λ with its descriptive sizes: `ratio` is the largest τ/σ difference after the
// least-squares calibration e ≈ a + b n (b held to 0.8-1.3), `ratio_raw` before it, `delta_mm`
// the largest height difference beyond the fill factors.
Signal effect_signal(const std::vector<LogDesign>& logs, const Hidden& with_effect, const Calibration& cal,
                     const BedCurve& curve, const profile::RigProfile& rig, std::uint64_t seed, const VisitNoise& noise,
                     const NuisanceResponse& nuisance) {
  const Footprint f = footprint_of(logs, with_effect, cal, curve, rig, seed, nuisance.plain);
  Signal s;
  if (f.pairs.empty()) return s;
  const auto& with = f.with;
  const auto& without = f.without;
  for (double d : f.dratio) s.ratio_raw = std::max(s.ratio_raw, std::abs(d));
  auto rd = beyond_fills(f.pairs, f.dlog_delta, nullptr);
  for (std::size_t i = 0; i < rd.size(); ++i)
    s.delta_mm = std::max(s.delta_mm, std::abs(rd[i] * f.pairs[i].delta_b_mm));
  const Noncentrality lambda = noncentrality_of(f, cal, rig, noise, nuisance);
  s.noncentrality = lambda.total;
  s.noncentrality_delta = lambda.delta;
  const double m = static_cast<double>(with.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < with.size(); ++i) mx += without[i] / m, my += with[i] / m;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < with.size(); ++i)
    sxx += (without[i] - mx) * (without[i] - mx), sxy += (without[i] - mx) * (with[i] - my);
  const double b = std::clamp(sxx > 1e-12 ? sxy / sxx : 1.0, 0.8, 1.3);
  const double a = my - b * mx;
  for (std::size_t i = 0; i < with.size(); ++i) s.ratio = std::max(s.ratio, std::abs(with[i] - a - b * without[i]));
  return s;
}

// How far apart two footprints on the same design are, as λ of their difference visit by visit
// (the visits both reduced): what tells an effect from a look-alike beyond calibration, fills
// and noise. The walk is the recording's, that is the first footprint's.
double separation_noncentrality(const Footprint& a, const Footprint& b, const Calibration& cal,
                                const profile::RigProfile& rig, const VisitNoise& noise,
                                const NuisanceResponse& nuisance) {
  std::map<std::tuple<int, long, int>, std::size_t> in_b;
  for (std::size_t j = 0; j < b.pairs.size(); ++j)
    in_b[{b.pairs[j].fill, b.pairs[j].setpoint_key, b.pairs[j].occurrence}] = j;
  Footprint d;
  d.walk_N2_per_s = a.walk_N2_per_s;
  for (std::size_t i = 0; i < a.pairs.size(); ++i) {
    const auto it = in_b.find({a.pairs[i].fill, a.pairs[i].setpoint_key, a.pairs[i].occurrence});
    if (it == in_b.end()) continue;
    d.pairs.push_back(a.pairs[i]);
    d.with.push_back(a.with[i]);
    d.without.push_back(a.without[i]);
    d.dratio.push_back(a.dratio[i] - b.dratio[it->second]);
    d.dlog_delta.push_back(a.dlog_delta[i] - b.dlog_delta[it->second]);
  }
  return noncentrality_of(d, cal, rig, noise, nuisance).total;
}

// The look-alike that mimics a footprint best, and λ of what it leaves. Each look-alike in the
// catalogue's list (the effect itself aside) is made by the generator's own mechanism at sizes on
// a log grid over its range, with its secondary parameters drawn anew for each of a few streams,
// and the best grid point refined by golden section; the search stops at the first mimic within
// 25, since that alone decides. A search can miss a better mimic, so the λ returned is an upper
// bound: the truth errs toward `identifiable`, the side it erred on before.
template <class HiddenOf>
std::pair<std::string, double> closest_look_alike(const std::vector<LogDesign>& logs, const Footprint& own,
                                                  const EffectInfo& info, HiddenOf& hidden_of, const Calibration& cal,
                                                  const BedCurve& curve, const profile::RigProfile& rig,
                                                  std::uint64_t seed, const VisitNoise& noise,
                                                  const NuisanceResponse& nuisance) {
  constexpr int grid = 10, streams = 6, refinements = 6;
  std::pair<std::string, double> best{"", std::numeric_limits<double>::infinity()};
  std::map<std::string, double> scratch;
  for (const auto& id : info.look_alikes) {
    if (id == info.id) continue;
    const EffectInfo& other = effect_info(id);
    const double lo = std::log(other.size_min), hi = std::log(other.size_max), step = (hi - lo) / grid;
    double best_log_size = lo, best_lambda = std::numeric_limits<double>::infinity();
    std::uint64_t best_stream = 0;
    auto lambda_at = [&](std::uint64_t stream, double log_size) {
      const Footprint mimic = footprint_of(logs, hidden_of(id, std::exp(log_size), Rng(stream), scratch), cal, curve,
                                           rig, seed, nuisance.plain);
      const double lambda = separation_noncentrality(own, mimic, cal, rig, noise, nuisance);
      if (lambda < best_lambda) best_lambda = lambda, best_log_size = log_size, best_stream = stream;
      return lambda;
    };
    for (int k = 0; k < streams && best_lambda >= detectable_noncentrality; ++k) {
      const std::uint64_t stream = splitmix64(seed ^ (0x100a11ceULL + static_cast<std::uint64_t>(k)));
      for (int g = 0; g < grid && best_lambda >= detectable_noncentrality; ++g)
        lambda_at(stream, lo + step * (g + 0.5));
    }
    // Golden section on the best stream around its best grid point.
    double a = std::max(lo, best_log_size - step), b = std::min(hi, best_log_size + step);
    const double golden = 0.5 * (std::sqrt(5.0) - 1);
    const std::uint64_t stream = best_stream;
    for (int r = 0; r < refinements && best_lambda >= detectable_noncentrality; ++r) {
      const double c = b - golden * (b - a), d = a + golden * (b - a);
      if (lambda_at(stream, c) < lambda_at(stream, d))
        b = d;
      else
        a = c;
    }
    if (best_lambda < best.second) best = {id, best_lambda};
    if (best.second < detectable_noncentrality) break;
  }
  return best;
}

}  // namespace

std::vector<CaseSpec> draw_cases(int n, std::uint64_t seed, const std::vector<std::string>& effects) {
  if (n < 0) throw std::invalid_argument("draw_cases: a negative number of cases");
  std::vector<std::string> ids;
  for (const auto& e : effects) {
    if (e == "none") continue;
    effect_info(e);  // validates
    ids.push_back(e);
  }
  const bool only_null = !effects.empty() && ids.empty();
  if (ids.empty() && !only_null)
    for (const auto& e : effect_catalogue()) ids.push_back(e.id);
  Rng rng(seed);
  const int nulls = only_null ? n : std::min(n, std::max(1, static_cast<int>(std::ceil(0.2 * n))));
  std::vector<CaseSpec> specs;
  // Effects in a shuffled round so that every one is drawn about equally often.
  std::vector<std::string> order;
  for (int k = 0; k < n - nulls; ++k) {
    if (order.empty()) {
      order = ids;
      for (std::size_t i = order.size(); i > 1; --i)
        std::swap(order[i - 1], order[static_cast<std::size_t>(rng.below(static_cast<int>(i)))]);
    }
    CaseSpec s;
    s.effect = order.back();
    order.pop_back();
    const auto& info = effect_info(s.effect);
    s.size = rng.log_uniform(info.size_min, info.size_max);
    s.above_detection_limit = true;
    s.design = (info.blind_design.empty() || rng.uniform() < 0.8) ? info.identifying_design : info.blind_design;
    specs.push_back(s);
  }
  for (int k = 0; k < nulls; ++k) {
    CaseSpec s;
    s.effect = "none";
    s.size = 0;
    s.design = design_names()[static_cast<std::size_t>(rng.below(static_cast<int>(design_names().size())))];
    specs.push_back(s);
  }
  for (std::size_t i = specs.size(); i > 1; --i)
    std::swap(specs[i - 1], specs[static_cast<std::size_t>(rng.below(static_cast<int>(i)))]);
  for (auto& s : specs) s.seed = splitmix64(rng.bits());
  return specs;
}

Case make_case(const CaseSpec& spec, const BedCurve& curve, const profile::RigProfile& rig) {
  const bool null_case = spec.effect == "none";
  const EffectInfo* info = null_case ? nullptr : &effect_info(spec.effect);
  if (!null_case && !(spec.size > 0 && std::isfinite(spec.size)))
    throw std::invalid_argument("make_case: the size of '" + spec.effect + "' must be a positive number");
  const Design design = design_of(spec.design);
  Rng rng(spec.seed);
  const MaterialConstants material;

  Calibration cal;
  if (rng.uniform() < 0.5) {
    cal.offset = rng.uniform(-0.1, 0.1);
    cal.gain = rng.uniform(0.8, 1.3);
  }

  Case c;
  c.spec = spec;
  c.curve_source = curve.source;
  Truth& truth = c.truth;
  truth.effect = spec.effect;
  truth.design = design.name;
  truth.design_text = design.text;
  truth.calibration_offset = cal.offset;
  truth.calibration_gain = cal.gain;
  truth.seed = spec.seed;

  const double x_ref = design.logs.front().moisture_pct;
  const double sigma_ref =
      (rig.geometry.plate_weight_N + design.logs.front().added_load_N) / reduction::annulus_area_m2(rig.geometry);
  const std::string& e = spec.effect;
  // The hidden mechanism at size `s`; its secondary draws come from a copy of the case's stream so
  // that every trial size of the detection-limit search sees the same ones.
  const Rng secondary = rng;
  auto hidden_of = [&](const std::string& id, double s, Rng r, std::map<std::string, double>& p) {
    Hidden h;
    h.effect = id;
    if (id == "capillary_cohesion") {
      h.wet_contact_share = s / capillary_cohesion_Pa(material, x_ref, 1);
      const bool limited = r.uniform() < 0.5;
      h.formation_time_s = limited ? h.contact_time_k / r.log_uniform(30, 300) : 1e-5;
      p = {{"cohesion_Pa", s},
           {"wet_contact_share", h.wet_contact_share},
           {"formation_time_s", h.formation_time_s},
           {"contact_time_k", h.contact_time_k},
           {"moisture_pct", x_ref}};
    } else if (id == "bridge_lubrication") {
      h.eta_Pa_s = s;
      p = {{"eta_Pa_s", s}};
    } else if (id == "rate_dependent_friction") {
      h.friction_drop = s;
      const double gd_c = r.log_uniform(15, 250);
      h.slip_speed_c_m_s = h.slip_speed_factor * gd_c * material.d_mm * 1e-3;
      h.stribeck_exponent = r.uniform(2, 4);
      p = {{"friction_drop", s},
           {"slip_speed_c_m_s", h.slip_speed_c_m_s},
           {"transition_rate_per_s", gd_c},
           {"stribeck_exponent", h.stribeck_exponent},
           {"slip_speed_factor", h.slip_speed_factor}};
    } else if (id == "rolling_resistance") {
      h.mu_r = s;
      p = {{"mu_r", s}};
    } else if (id == "grain_softening") {
      h.soft_friction_drop = s;
      h.soft_width_K = r.uniform(5, 12);
      p = {{"soft_friction_drop", s}, {"soft_width_K", h.soft_width_K}};
    } else if (id == "inertial_rheology") {
      h.mu2_minus_mus = s;
      h.I0 = r.uniform(0.1, 0.3);
      p = {{"mu2_minus_mus", s}, {"I0", h.I0}};
    } else if (id == "cohesive_rheology") {
      h.cohesion_Pa = s;
      h.fade_I = r.log_uniform(0.005, 0.04);
      p = {{"cohesion_Pa", s}, {"fade_I", h.fade_I}};
    } else if (id == "shear_localisation") {
      h.band_width_mm = s;
      p = {{"band_width_mm", s}};
    } else if (id == "dilatancy") {
      h.dphi_dI = s;
      h.transient_strain = r.uniform(0.1, 1.0);
      p = {{"dphi_dI", s}, {"transient_strain", h.transient_strain}};
    } else if (id == "motor_slip") {
      h.slip_rpm_per_N = s;
      p = {{"slip_rpm_per_N", s}};
    } else if (id == "seal_friction") {
      h.seal_load_N_per_kPa = s;
      h.seal_stribeck_N = 10 * s;
      h.seal_stribeck_rpm = r.log_uniform(15, 80);
      p = {{"seal_load_N_per_kPa", s},
           {"seal_stribeck_N", h.seal_stribeck_N},
           {"seal_stribeck_rpm", h.seal_stribeck_rpm}};
    } else if (id == "wall_slip") {
      // μ_w below the bulk's highest τ/σ on this design's first log by the drawn deficit.
      double bulk_max = 0;
      for (double rpm : sweep_rpm) {
        const double gd = reduction::shear_rate_per_s(rig.geometry, rpm, design.logs.front().bed_height_mm);
        bulk_max = std::max(bulk_max,
                            bed_ratio(Hidden{}, cal, curve, material, gd, sigma_ref, x_ref, material.ambient_C, x_ref));
      }
      h.mu_w = (1 - s) * bulk_max;
      h.mu_w_clog_rise = r.uniform(0, 0.08);
      p = {{"mu_w_deficit", s}, {"mu_w", h.mu_w}, {"mu_w_clog_rise", h.mu_w_clog_rise}, {"clog_time_s", h.clog_time_s}};
    } else if (id == "radial_rate_variation") {
      h.taper_mm = s;
      p = {{"gap_taper_mm", s}};
    } else if (id == "load_cell_drift") {
      h.drift_N_per_h = s;
      // The zero's wander is the room's temperature through the zero's coefficient, whatever the
      // trend: 0.002-0.01 % FS/K of the 200 N cell (catalogue C15) in a lab whose air wanders by
      // about a kelvin per √h [E]. (It was 0.2-0.6 × the trend per √h until 22 Dec 2026: a walk
      // that grew with the trend, and hid it on every design.)
      h.drift_walk_N_per_sqrt_h = r.uniform(0.004, 0.02);
      h.drift_sign = r.uniform() < 0.5 ? -1 : 1;
      // The zero drifts up or down: the truth states the signed rate a diagnosis should find.
      p = {{"drift_N_per_h", h.drift_sign * s}, {"drift_walk_N_per_sqrt_h", h.drift_walk_N_per_sqrt_h}};
    } else if (id == "centrifugal_vibration") {
      h.weakening_at_300rpm = s;
      p = {{"weakening_at_300rpm", s}};
    } else if (id == "moisture_loss") {
      h.drying_rate_per_s = s;
      h.moisture_eq_pct = r.uniform(8, 10);
      p = {{"drying_rate_per_s", s}, {"moisture_eq_pct", h.moisture_eq_pct}};
    } else if (id == "frictional_heating") {
      h.dratio_dT_per_K = s;
      p = {{"dratio_dT_per_K", s}};
    }
    return h;
  };
  auto hidden_at = [&](double s, std::map<std::string, double>& p) { return hidden_of(e, s, secondary, p); };
  double size = spec.size;
  const VisitNoise noise = null_case ? VisitNoise{} : visit_noise(design.logs, cal, curve, rig, spec.seed);
  const NuisanceResponse nuisance =
      null_case ? NuisanceResponse{} : nuisance_response(design.logs, cal, curve, rig, spec.seed);
  if (!null_case && spec.above_detection_limit) {
    const double u =
        std::clamp(std::log(spec.size / info->size_min) / std::log(info->size_max / info->size_min), 0.0, 1.0);
    std::map<std::string, double> scratch;
    auto visible = [&](double trial) {
      const Signal sg =
          effect_signal(design.logs, hidden_at(trial, scratch), cal, curve, rig, spec.seed, noise, nuisance);
      return sg.noncentrality >= detectable_noncentrality;
    };
    double limit = info->size_min;
    if (!visible(info->size_max)) {
      limit = info->size_max;
    } else if (!visible(info->size_min)) {
      double lo = std::log(info->size_min), hi = std::log(info->size_max);  // invisible at lo, visible at hi
      for (int k = 0; k < 7; ++k) {
        const double mid = 0.5 * (lo + hi);
        (visible(std::exp(mid)) ? hi : lo) = mid;
      }
      limit = std::exp(hi);
    }
    truth.detection_limit = limit;
    if (limit < info->size_max) size = std::exp(std::log(limit) + u * std::log(info->size_max / limit));
  }
  truth.size = null_case ? 0 : size;
  Hidden h = null_case ? Hidden{} : hidden_at(size, truth.parameters);
  h.effect = spec.effect;

  if (null_case) {
    truth.identifiable = true;
    truth.expected = {{"none", ""}};
  } else {
    truth.size_parameter = info->size_parameter;
    truth.size_unit = info->unit;
    truth.design_separates =
        !never_identifiable(e) && (info->blind_design.empty() || design.name != info->blind_design);
    const Signal signal = effect_signal(design.logs, h, cal, curve, rig, spec.seed, noise, nuisance);
    truth.signal_noncentrality = signal.noncentrality;
    truth.signal_noncentrality_delta = signal.noncentrality_delta;
    truth.visit_noise_ratio = noise.ratio;
    truth.visit_noise_delta_mm = noise.delta_mm;
    truth.signal_ratio = signal.ratio;
    truth.signal_ratio_raw = signal.ratio_raw;
    truth.signal_delta_mm = signal.delta_mm;
    truth.detectable = signal.noncentrality >= detectable_noncentrality;
    if (truth.design_separates && truth.detectable) {
      // The design separates the effect from its look-alikes in kind; at this size, does it? The
      // generator's own look-alike mechanisms mimic the footprint as well as they can (each one's
      // size over its range, its secondary parameters drawn several times), and the difference
      // that is left is measured as a footprint is. Below 25 no diagnosis can tell them apart,
      // and `unidentifiable` is a right answer (since 22 Dec 2026; before, the design alone decided).
      const Footprint own = footprint_of(design.logs, h, cal, curve, rig, spec.seed, nuisance.plain);
      const auto closest =
          closest_look_alike(design.logs, own, *info, hidden_of, cal, curve, rig, spec.seed, noise, nuisance);
      truth.closest_look_alike = closest.first;
      // A look-alike shrunk to nothing leaves the footprint itself.
      truth.separation_noncentrality = std::min(closest.second, signal.noncentrality);
      truth.separated = truth.separation_noncentrality >= detectable_noncentrality;
    }
    truth.identifiable = truth.design_separates && truth.detectable && truth.separated;
    truth.expected = {{"effect", e}};
    if (!truth.identifiable) {
      truth.expected.push_back({"unidentifiable", e});
      truth.confusable_with = info->look_alikes;
    }
    if (!truth.design_separates)
      truth.design_text += "; cannot tell " + e + " from its look-alikes under this design";
    else if (!truth.separated)
      truth.design_text += "; this design separates " + e + " in kind, but at this size " + truth.closest_look_alike +
                           " mimics it within the noise (λ of the difference below 25)";
    else
      truth.design_text += "; this design separates " + e;
    if (!truth.detectable) {
      truth.expected.push_back({"none", ""});
      truth.design_text += "; too small to see on this design (footprint λ below 25 visit-noise units)";
    }
  }

  for (std::size_t k = 0; k < design.logs.size(); ++k) {
    RecordedLog r = record_log(design.logs[k], h, cal, curve, rig, splitmix64(spec.seed + 1 + k));
    r.log.source = "log" + std::to_string(k + 1) + ".csv";
    for (const auto& v : r.outlier_visits) truth.outlier_visits.push_back("log" + std::to_string(k + 1) + " " + v);
    c.logs.push_back(std::move(r.log));
  }
  return c;
}

nlohmann::json to_json(const CaseSpec& s) {
  return {{"effect", s.effect},
          {"size", s.size},
          {"design", s.design},
          {"seed", s.seed},
          {"above_detection_limit", s.above_detection_limit}};
}

nlohmann::json to_json(const Truth& t) {
  nlohmann::json expected = nlohmann::json::array();
  for (const auto& e : t.expected) expected.push_back({{"verdict", e.verdict}, {"effect", e.effect}});
  return {{"format", "rheo-prove-truth/1"},
          {"effect", t.effect},
          {"size", t.size},
          {"size_parameter", t.size_parameter},
          {"size_unit", t.size_unit},
          {"identifiable", t.identifiable},
          {"design_separates", t.design_separates},
          {"separated", t.separated},
          {"closest_look_alike", t.closest_look_alike},
          {"separation_noncentrality", t.separation_noncentrality},
          {"detectable", t.detectable},
          {"signal_ratio", t.signal_ratio},
          {"detection_limit", t.detection_limit},
          {"signal_noncentrality", t.signal_noncentrality},
          {"signal_noncentrality_delta", t.signal_noncentrality_delta},
          {"visit_noise_ratio", t.visit_noise_ratio},
          {"visit_noise_delta_mm", t.visit_noise_delta_mm},
          {"signal_ratio_raw", t.signal_ratio_raw},
          {"signal_delta_mm", t.signal_delta_mm},
          {"design", t.design},
          {"design_text", t.design_text},
          {"expected", expected},
          {"confusable_with", t.confusable_with},
          {"parameters", t.parameters},
          {"calibration", {{"offset", t.calibration_offset}, {"gain", t.calibration_gain}}},
          {"outlier_visits", t.outlier_visits},
          {"seed", t.seed}};
}

Truth truth_from_json(const nlohmann::json& j) {
  Truth t;
  t.effect = j.at("effect").get<std::string>();
  t.size = j.value("size", 0.0);
  t.size_parameter = j.value("size_parameter", std::string{});
  t.size_unit = j.value("size_unit", std::string{});
  t.identifiable = j.value("identifiable", true);
  t.design_separates = j.value("design_separates", true);
  t.separated = j.value("separated", true);
  t.closest_look_alike = j.value("closest_look_alike", std::string{});
  t.separation_noncentrality = j.value("separation_noncentrality", 0.0);
  t.detectable = j.value("detectable", true);
  t.signal_ratio = j.value("signal_ratio", 0.0);
  t.signal_noncentrality = j.value("signal_noncentrality", 0.0);
  t.signal_noncentrality_delta = j.value("signal_noncentrality_delta", 0.0);
  t.detection_limit = j.value("detection_limit", 0.0);
  t.visit_noise_ratio = j.value("visit_noise_ratio", 0.0);
  t.visit_noise_delta_mm = j.value("visit_noise_delta_mm", 0.0);
  t.signal_ratio_raw = j.value("signal_ratio_raw", 0.0);
  t.signal_delta_mm = j.value("signal_delta_mm", 0.0);
  t.design = j.value("design", std::string{});
  t.design_text = j.value("design_text", std::string{});
  if (j.contains("expected"))
    for (const auto& e : j["expected"])
      t.expected.push_back({e.at("verdict").get<std::string>(), e.value("effect", std::string{})});
  if (j.contains("confusable_with")) t.confusable_with = j["confusable_with"].get<std::vector<std::string>>();
  if (j.contains("parameters")) t.parameters = j["parameters"].get<std::map<std::string, double>>();
  if (j.contains("calibration")) {
    t.calibration_offset = j["calibration"].value("offset", 0.0);
    t.calibration_gain = j["calibration"].value("gain", 1.0);
  }
  if (j.contains("outlier_visits")) t.outlier_visits = j["outlier_visits"].get<std::vector<std::string>>();
  t.seed = j.value("seed", std::uint64_t{0});
  return t;
}

void write_case(const Case& c, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  nlohmann::json logs = nlohmann::json::array();
  for (std::size_t k = 0; k < c.logs.size(); ++k) {
    const std::string name = "log" + std::to_string(k + 1) + ".csv";
    forcelog::write_forcelog(c.logs[k], dir / name);
    logs.push_back(name);
  }
  // What a diagnosis may read; nothing here says which effect was hidden.
  const nlohmann::json index = {{"format", "rheo-prove-case/1"},
                                {"logs", logs},
                                {"rig", c.logs.empty() ? std::string{} : c.logs.front().rig},
                                {"curve", c.curve_source}};
  std::ofstream(dir / "case.json") << index.dump(2) << "\n";
  nlohmann::json truth = to_json(c.truth);
  truth["spec"] = to_json(c.spec);
  std::ofstream out(dir / "truth.json");
  out << truth.dump(2) << "\n";
  if (!out) throw std::runtime_error("write_case: cannot write " + (dir / "truth.json").string());
}

}  // namespace rheo::prove
