// The diagnosis pipeline: visits → baseline → locate → candidates → selection → verdict → text.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

#include "diagnose/baseline.hpp"
#include "diagnose/candidate.hpp"
#include "diagnose/diagnosis.hpp"
#include "diagnose/fit.hpp"
#include "diagnose/locate.hpp"
#include "diagnose/model.hpp"
#include "reduction/equations.hpp"

namespace rheo::diagnose {
namespace {

// Evidence thresholds (Kass & Raftery 1995, on the BIC scale): a term must lower the BIC by 14 to
// be named — beyond their "very strong" 10, because 17 candidates with flexible shapes are tried
// on every diagnosis and the proof's null cases with clustered outlier visits reached −13 — and
// candidates within 6 of the best ("positive" evidence at most) cannot be told apart. A term must
// also predict held-out data better than the baseline.
constexpr double name_threshold_bic = -14;
constexpr double tie_threshold_bic = 6;
constexpr double heldout_improvement = 0.98;
// BIC judges a law on the visits it was fitted to, the held-out errors on the visits it was not
// shown. A supported candidate whose best held-out error (as a share of the baseline's) is this many
// times another supported candidate's is not an explanation beside it, whatever its BIC: the fills'
// own offsets can take up a law's level in-sample (cohesion's c/σ when each fill has its own σ) and
// leave a rival to fit the scatter that remains, which it then cannot predict.
constexpr double out_of_sample_dominance = 2;
// A visit that disagrees with its repetitions by this many robust SDs is an outlier (reported).
constexpr double outlier_robust_sd = 6;
// ... and one the repetitions cannot vote on, this many robust SDs from the calibrated simulation
// while its repetitions are not.
constexpr double isolated_outlier_robust_sd = 4.5;
// An effect must move the calibrated prediction by at least this much (RMS over the visits, in
// τ/σ) to be named: below it, it is smaller than the rig's repeatability from fill to fill and
// no lab decision would change.
constexpr double minimum_footprint = 0.002;
// ... or by half that where the evidence is more than twice the naming threshold: an effect below
// the fill-to-fill repeatability but far beyond anything the noise makes. The null cases' spurious
// laws reached ΔBIC −20 at such footprints (seal friction with tares first and last, heating on a
// plain sweep; rheo prove --effects none, seeds 7-9), a frictional heating of 3 K at −45.
constexpr double minimum_footprint_strong = 0.001;
constexpr double strong_evidence_bic = -30;
// ... or the predicted bed height by this much (RMS, mm): the visit scatter floor of the height
// (model.hpp), below which a height change is the LVDT's resolution, not the bed [E].
constexpr double minimum_height_footprint_mm = 0.003;
// ... or the cell speed the visits were recorded at by this share (RMS of the relative error): a
// drive with slip compensation holds its speed to 0.5-1 % (catalogue C11), so a speed error below
// 1 % is the drive's own accuracy, while one above it moves every rate the lab reports. (A shear
// band's rate is not a misread speed: it rescales γ̇ through τ/σ, where its footprint is judged.)
constexpr double minimum_speed_footprint = 0.01;

VisitColumns columns(const DiagnosisInput& in) {
  const auto& visits = in.visits.visits;
  if (visits.empty()) {
    throw std::runtime_error(fmt::format("{}: no work visits with a steady window to diagnose",
                                         in.log_sources.empty() ? "diagnosis" : in.log_sources.front()));
  }
  if (in.rigs.empty()) throw std::runtime_error("diagnosis: no rig profile");
  for (std::size_t k = 1; k < in.rigs.size(); ++k) {
    if (in.rigs[k].id != in.rigs[0].id) {
      throw std::runtime_error(
          fmt::format("{}: recorded on rig '{}', but {} was recorded on '{}'; diagnose logs of one "
                      "rig together",
                      k < in.log_sources.size() ? in.log_sources[k] : "log", in.rigs[k].id,
                      in.log_sources.empty() ? "the first log" : in.log_sources[0], in.rigs[0].id));
    }
  }
  VisitColumns c;
  const auto& g = in.rigs.front().geometry;
  c.inner_radius_mm = g.inner_radius_mm;
  c.outer_radius_mm = g.outer_radius_mm;
  c.mean_radius_mm = 0.5 * g.mean_diameter_mm;
  c.area_m2 = reduction::annulus_area_m2(g);
  c.torque_factor_Pa_per_N = reduction::shear_stress_Pa(g, 1.0, 0.0);  // Eq. 3 per newton of F_t
  c.log_sources = in.log_sources;
  std::map<std::pair<std::size_t, int>, int> fill_id;
  std::size_t logs = 0;
  std::map<std::string, std::size_t> channel_count;
  for (const auto& v : visits) {
    for (const auto& [name, ch] : v.extra) channel_count[name]++;
  }
  std::vector<std::string> channel_names;
  for (const auto& [name, count] : channel_count)
    if (count == visits.size() && name != "drive_freq_hz") channel_names.push_back(name);
  for (const auto& v : visits) {
    c.ratio.push_back(v.ratio);
    c.ratio_se.push_back(std::max(v.ratio_se, 1e-5));
    c.gamma_dot_per_s.push_back(v.stresses.gamma_dot_per_s);
    c.sigma_Pa.push_back(v.stresses.sigma_Pa);
    c.tau_Pa.push_back(v.stresses.tau_Pa);
    c.n_rpm.push_back(v.n_rpm.mean);
    c.setpoint_rpm.push_back(v.setpoint_rpm);
    c.delta_mm.push_back(v.delta_mm.mean);
    c.delta_se_mm.push_back(v.delta_mm.se);
    c.Ft_N.push_back(v.Ft_N.mean);
    c.Fn_N.push_back(v.Fn_N.mean);
    c.moisture_pct.push_back(v.moisture_pct.value_or(std::numeric_limits<double>::quiet_NaN()));
    c.elapsed_s.push_back(v.elapsed_s);
    c.strain.push_back(v.strain);
    c.tare_gap_s.push_back(v.t_mid_s - v.tare_t_mid_s);
    c.tare_lower_rpm.push_back(v.tare.interpolated ? v.tare.lower_rpm : v.setpoint_rpm);
    c.tare_upper_rpm.push_back(v.tare.interpolated ? v.tare.upper_rpm : v.setpoint_rpm);
    c.tare_Ft_N.push_back(v.tare.Ft_N);
    c.tare_t_s.push_back(v.tare_t_mid_s - (v.t_mid_s - v.elapsed_s));
    c.tare_own.push_back(v.tare.same_repetition && !v.tare.interpolated ? 1 : 0);
    c.Ft_variance_N2.push_back(v.Ft_variance_N2);
    c.log.push_back(static_cast<int>(v.log_index));
    logs = std::max(logs, v.log_index + 1);
    c.rep.push_back(v.rep);
    c.leg.push_back(v.leg == reduction::Leg::up ? 0 : v.leg == reduction::Leg::down ? 1 : 2);
    auto [it, fresh] = fill_id.try_emplace({v.log_index, v.rep}, static_cast<int>(fill_id.size()));
    c.fill.push_back(it->second);
    for (const auto& name : channel_names) c.channels[name].push_back(v.extra.at(name).mean);
  }
  c.fills = fill_id.size();
  c.curves_give_solid_fraction = !in.curves.empty();
  for (const auto& curve : in.curves)
    for (const auto& p : curve.points)
      if (!(p.solid_fraction > 0)) c.curves_give_solid_fraction = false;
  c.logs = logs;
  while (c.log_sources.size() < logs) c.log_sources.push_back(fmt::format("log {}", c.log_sources.size() + 1));
  c.moisture_after_pct.resize(logs);
  for (std::size_t k = 0; k < logs; ++k) {
    const auto it = in.log_metadata_moisture_after.find(c.log_sources[k]);
    if (it != in.log_metadata_moisture_after.end()) c.moisture_after_pct[k] = std::stod(it->second);
  }
  for (const auto& curve : in.curves) {
    if (curve.particle_d_mm > 0) c.particle_d_mm = curve.particle_d_mm;
    if (curve.particle_density_kg_m3 > 0) c.particle_density_kg_m3 = curve.particle_density_kg_m3;
  }
  return c;
}

// Which curve predicts which log: one curve for all, one per log in order, or matched by moisture.
std::vector<std::size_t> curve_of_log(const DiagnosisInput& in, std::size_t logs) {
  std::vector<std::size_t> out(logs, 0);
  if (in.curves.size() <= 1) return out;
  if (in.curves.size() == logs) {
    for (std::size_t k = 0; k < logs; ++k) out[k] = k;
    return out;
  }
  std::vector<std::optional<double>> moisture(logs);
  for (const auto& v : in.visits.visits) moisture[v.log_index] = v.moisture_pct;
  for (std::size_t k = 0; k < logs; ++k) {
    double best = 1e300;
    bool found = false;
    for (std::size_t c = 0; c < in.curves.size(); ++c) {
      if (!moisture[k] || !in.curves[c].moisture_pct) continue;
      const double d = std::abs(*moisture[k] - *in.curves[c].moisture_pct);
      if (d < best) {
        best = d;
        out[k] = c;
        found = true;
      }
    }
    if (!found)
      throw std::runtime_error(fmt::format("{}: {} simulated curves for {} logs, and no moisture to match them by",
                                           k < in.log_sources.size() ? in.log_sources[k] : "log", in.curves.size(),
                                           logs));
  }
  return out;
}

// Outliers: a visit far from the median of its repetitions (same log, leg and setpoint), in
// units of the pooled median absolute deviation of all such groups. Only where a setpoint has
// three or more repetitions, so that a systematic effect (in every repetition) is never removed.
std::vector<char> screen_outliers(const VisitColumns& v, std::vector<std::string>& notes) {
  std::vector<char> use(v.size(), 1);
  std::map<std::tuple<int, int, long>, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < v.size(); ++i)
    groups[{v.log[i], v.leg[i], std::lround(v.setpoint_rpm[i] * 100)}].push_back(i);
  std::vector<double> dev(v.size(), 0.0), all;
  for (const auto& [key, members] : groups) {
    if (members.size() < 3) continue;
    std::vector<double> x;
    for (auto i : members) x.push_back(v.ratio[i]);
    std::nth_element(x.begin(), x.begin() + static_cast<long>(x.size() / 2), x.end());
    const double med = x[x.size() / 2];
    for (auto i : members) {
      dev[i] = v.ratio[i] - med;
      all.push_back(std::abs(dev[i]));
    }
  }
  if (all.size() < 6) return use;
  std::nth_element(all.begin(), all.begin() + static_cast<long>(all.size() / 2), all.end());
  const double scale = 1.4826 * all[all.size() / 2];
  if (!(scale > 0)) return use;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::abs(dev[i]) > outlier_robust_sd * scale) {
      use[i] = 0;
      notes.push_back(
          fmt::format("{}: the visit at {:g} rpm, repetition {}, left out as an outlier (τ/σ {:.3f}, {:.1f} "
                      "robust SDs from its repetitions)",
                      v.log_sources[static_cast<std::size_t>(v.log[i])], v.setpoint_rpm[i], v.rep[i], v.ratio[i],
                      std::abs(dev[i]) / scale));
    }
  }
  return use;
}

// Outliers the repetitions cannot vote on (two fills, or one): a visit far from the calibrated
// baseline with its fill's offset, in units of the robust SD of all such residuals, whose
// repetitions at the same setpoint are not off the same way. A systematic effect is in every
// repetition and is never removed. (The fill's offset is taken off first: two fills a few
// thousandths apart would otherwise set the scale, and hide a lump five times the visit scatter.)
void screen_isolated_outliers(const VisitColumns& v, const GlsFit& base, std::vector<char>& use,
                              std::vector<std::string>& notes) {
  std::vector<double> r(v.size()), a;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto fill = static_cast<std::size_t>(v.fill[i]);
    r[i] = v.ratio[i] - base.fitted[i] - (fill < base.fill_offset.size() ? base.fill_offset[fill] : 0.0);
    if (use[i]) a.push_back(std::abs(r[i]));
  }
  if (a.size() < 8) return;
  std::nth_element(a.begin(), a.begin() + static_cast<long>(a.size() / 2), a.end());
  const double scale = 1.4826 * a[a.size() / 2];
  if (!(scale > 0)) return;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!use[i] || std::abs(r[i]) <= isolated_outlier_robust_sd * scale) continue;
    bool siblings = false, sibling_agrees = false;
    for (std::size_t j = 0; j < v.size(); ++j) {
      if (j == i || v.log[j] != v.log[i] || v.leg[j] != v.leg[i] ||
          std::abs(v.setpoint_rpm[j] - v.setpoint_rpm[i]) > 1e-6)
        continue;
      siblings = true;
      if (r[j] * r[i] > 0 && std::abs(r[j]) > 0.5 * isolated_outlier_robust_sd * scale) sibling_agrees = true;
    }
    if (!siblings || sibling_agrees) continue;
    use[i] = 0;
    notes.push_back(
        fmt::format("{}: the visit at {:g} rpm, repetition {}, left out as an outlier (τ/σ {:.3f}, {:.1f} "
                    "robust SDs from the calibrated simulation, its repetitions are not)",
                    v.log_sources[static_cast<std::size_t>(v.log[i])], v.setpoint_rpm[i], v.rep[i], v.ratio[i],
                    std::abs(r[i]) / scale));
  }
}

FitSummary summary(const VisitColumns& v, const ModelFit& f, const std::vector<char>& use) {
  FitSummary s;
  double ss = 0, mean = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (use[i]) {
      mean += v.ratio[i];
      ++n;
    }
  mean /= static_cast<double>(n);
  double tot = 0, ss_conditional = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!use[i]) continue;
    const double r = v.ratio[i] - f.gls.fitted[i];
    const double r_conditional = r - f.gls.fill_offset[static_cast<std::size_t>(v.fill[i])];
    ss += r * r;
    ss_conditional += r_conditional * r_conditional;
    tot += (v.ratio[i] - mean) * (v.ratio[i] - mean);
  }
  s.rmse = std::sqrt(ss / static_cast<double>(n));
  s.rmse_with_fill_offsets = std::sqrt(ss_conditional / static_cast<double>(n));
  s.r_squared = tot > 0 ? 1 - ss / tot : 0;
  s.chi2_red = f.gls.chi2 / std::max(1.0, static_cast<double>(n) - f.parameters);
  s.bic = f.bic;
  s.heldout_rmse = f.heldout_rmse;
  return s;
}

struct Tried {
  const Candidate* candidate = nullptr;
  ModelFit fit{};
  bool constrained = true;
  std::string why_not{};
  double delta_bic = 0;
  double footprint = 0;            // RMS change of the calibrated prediction, τ/σ
  double height_footprint_mm = 0;  // RMS change of the predicted bed height
  double speed_footprint = 0;      // RMS relative error of the recorded cell speed
  double height_heldout_mm = 0;
  double visit_heldout = 0;  // RMSE with visits left out within their fills, τ/σ
  // The best of its held-out errors (whole fills, visits within fills, bed heights) as a share of
  // the baseline's same error: below 1, it predicts what it was not shown.
  double heldout_share = 1;
  bool supported = false;
  std::string at_range_edge{};  // the parameter whose fit ran to the end of its physical range, if any
  bool material() const {
    return footprint >= minimum_footprint ||
           (footprint >= minimum_footprint_strong && delta_bic <= strong_evidence_bic) ||
           height_footprint_mm >= minimum_height_footprint_mm || speed_footprint >= minimum_speed_footprint;
  }
  // Whether its law touches τ/σ or the bed height at all (a law that does not leaves it unchanged
  // to rounding; the thresholds are far below any noise).
  bool moves_ratio() const { return footprint > 1e-6; }
  bool moves_height() const { return height_footprint_mm > 1e-6; }
};

// A law of one parameter whose fit runs to the end of its physical range does not explain the
// residual: the data ask for more than the physics allows (a drive slipping by 40 % of its speed,
// to follow two lumps at one speed), and what it fits is something else. (With two or more, a fit
// at one end is often a ridge: a drying whose rate and depth only show as their ratio runs the
// depth to its end and the time with it, and explains the data well.) The parameter's name, or
// nothing.
std::string at_range_edge(const ModelFit& f) {
  constexpr double edge_share = 1e-3;  // of the range (of its logarithm on a log scale)
  if (f.specs.size() != 1 || f.theta.size() != 1) return {};
  const auto& spec = f.specs.front();
  const double x = f.theta.front();
  const bool log_scale = spec.log_scale && spec.low > 0 && x > 0;
  const double lo = log_scale ? std::log(spec.low) : spec.low, hi = log_scale ? std::log(spec.high) : spec.high;
  const double at = log_scale ? std::log(x) : x;
  return hi > lo && std::min(at - lo, hi - at) < edge_share * (hi - lo) ? spec.name : std::string{};
}

// Two laws are rival explanations only where both move the same measurement. One that moves only
// τ/σ and one that moves only the bed height explain different residuals: both can be true at once
// (capillary bridges raise τ/σ as 1/σ and loosen the packing as the rate rises, Rognon et al. 2008,
// catalogue B8), so neither's fit or held-out error says anything against the other's.
bool compete(const Tried& a, const Tried& b) {
  return (a.moves_ratio() && b.moves_ratio()) || (a.moves_height() && b.moves_height());
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

// The simulated curve's own variance at each visit, for the locating step's weights (the fit
// itself treats each simulated point's error as one random effect, model.hpp).
std::vector<double> simulation_variance(const VisitColumns& v, const Baseline& baseline) {
  std::vector<double> var(v.size(), 0.0);
  for (std::size_t i = 0; i < v.size(); ++i) var[i] = baseline.ratio_variance_at(i, v.gamma_dot_per_s[i]);
  return var;
}

std::vector<double> half_widths(const ModelFit& f) {
  std::vector<double> hw(f.theta.size());
  for (std::size_t j = 0; j < hw.size(); ++j) hw[j] = 0.5 * (f.ci_high[j] - f.ci_low[j]);
  return hw;
}

}  // namespace

Diagnosis diagnose(const DiagnosisInput& input) {
  VisitColumns v = columns(input);
  const Baseline baseline(input.curves, curve_of_log(input, v.logs), v);
  baseline.check_coverage(v);
  v.simulation_var = simulation_variance(v, baseline);
  const Model model(v, baseline);
  std::vector<std::string> notes = input.visits.warnings;
  std::vector<char> use = screen_outliers(v, notes);
  FitOptions options;
  options.seed = input.seed;
  {
    const ModelFit first = fit_model(model, {}, use, options);
    screen_isolated_outliers(v, first.gls, use, notes);
  }

  Diagnosis d;
  const auto folds = heldout_folds(v, use);
  const auto visit_folds = interleaved_folds(v, use);
  ModelFit base = fit_model(model, {}, use, options);
  base.heldout_rmse = heldout_rmse(model, base, folds, use, options);
  const double base_visit_heldout = heldout_rmse(model, base, visit_folds, use, options);
  // The bed height is predicted from the other visits of the same fill (its level is the fill's own).
  const double base_height_heldout = height_heldout_rmse(model, base, visit_folds, use, options);
  d.fit_before = summary(v, base, use);

  const Location where = locate(v, base, use);
  d.mismatch = where.mismatch;

  std::vector<Tried> tried;
  for (const auto& c : candidates()) {
    Tried t;
    t.candidate = c.get();
    if (auto why = c->cannot_constrain(v)) {
      t.constrained = false;
      t.why_not = *why;
      tried.push_back(std::move(t));
      continue;
    }
    const auto variants = c->variants(v);
    for (std::size_t k = 0; k < variants.size(); ++k) {
      ModelFit f = fit_model(model, {{c.get(), k}}, use, options);
      if (f.bic < t.fit.bic) t.fit = std::move(f);
    }
    t.fit.heldout_rmse = heldout_rmse(model, t.fit, folds, use, options);
    // A trend in time is extrapolated when a whole fill is left out; visits left out within their
    // fills test the law's shape without that. Either must improve on the baseline.
    const double visit_heldout = heldout_rmse(model, t.fit, visit_folds, use, options);
    t.visit_heldout = visit_heldout;
    auto share = [](double candidate, double reference) {
      return reference > 0 && std::isfinite(candidate) ? candidate / reference : 1.0;
    };
    t.heldout_share = std::min(share(t.fit.heldout_rmse, base.heldout_rmse), share(visit_heldout, base_visit_heldout));
    t.delta_bic = t.fit.bic - base.bic;
    double footprint = 0;
    std::size_t n_used = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!use[i]) continue;
      footprint += std::pow(t.fit.gls.fitted[i] - base.gls.fitted[i], 2);
      ++n_used;
    }
    t.footprint = std::sqrt(footprint / static_cast<double>(std::max<std::size_t>(n_used, 1)));
    {
      Prediction moved;
      predict(model, t.fit.terms, t.fit.theta, moved);
      double rate = 0;
      for (std::size_t i = 0; i < v.size(); ++i)
        if (use[i]) rate += std::pow(moved.speed_factor[i] - 1, 2);
      t.speed_footprint = std::sqrt(rate / static_cast<double>(std::max<std::size_t>(n_used, 1)));
    }
    bool predicts = t.fit.heldout_rmse < heldout_improvement * base.heldout_rmse ||
                    visit_heldout < heldout_improvement * base_visit_heldout;
    if (model.fits_heights()) {
      double moved = 0;
      for (std::size_t i = 0; i < v.size(); ++i)
        if (use[i]) moved += std::pow(t.fit.gls.height_fitted[i] - base.gls.height_fitted[i], 2);
      t.height_footprint_mm = std::sqrt(moved / static_cast<double>(std::max<std::size_t>(n_used, 1)));
      if (t.height_footprint_mm > 1e-6) {
        t.height_heldout_mm = height_heldout_rmse(model, t.fit, visit_folds, use, options);
        predicts = predicts || t.height_heldout_mm < heldout_improvement * base_height_heldout;
        t.heldout_share = std::min(t.heldout_share, share(t.height_heldout_mm, base_height_heldout));
      }
    }
    t.at_range_edge = at_range_edge(t.fit);
    t.supported = t.delta_bic <= name_threshold_bic && predicts && t.at_range_edge.empty();
    tried.push_back(std::move(t));
  }
  std::vector<Tried*> supported;
  for (auto& t : tried)
    if (t.supported) supported.push_back(&t);
  std::sort(supported.begin(), supported.end(), [](const Tried* a, const Tried* b) { return a->fit.bic < b->fit.bic; });
  if (!supported.empty()) {
    std::vector<Tried*> kept;
    for (auto* t : supported) {
      // The best predictor among the laws that explain what this one explains.
      const Tried* predictor = t;
      for (const Tried* u : supported)
        if (compete(*t, *u) && u->heldout_share < predictor->heldout_share) predictor = u;
      if (t->heldout_share > out_of_sample_dominance * predictor->heldout_share) {
        notes.push_back(fmt::format(
            "{} fits the visits it was shown (ΔBIC {:.1f}) but predicts the left-out ones only to {:.0f} % of the "
            "baseline's error, where {} reaches {:.0f} %: not named",
            t->candidate->id(), t->delta_bic, 100 * t->heldout_share, predictor->candidate->id(),
            100 * predictor->heldout_share));
        t->supported = false;
      } else {
        kept.push_back(t);
      }
    }
    supported = std::move(kept);
  }
  // The best explanation sets the size of the mismatch: when it moves the prediction by less than
  // the rig's repeatability, nothing is named (a worse-fitting candidate with a larger footprint
  // would only be fitting the noise harder). Unless a rival explains the same residual within the
  // tie threshold and is material: then the data cannot say whether the mismatch is a negligible
  // drift of the zero or a drying that moves τ/σ by 0.003, and both are named as undecided. (On
  // the proof's 400 null cases of seeds 7-10 no such pair occurs; on its drift checks, moisture
  // loss behind a drift within 2-4 in BIC does.)
  const bool best_immaterial = !supported.empty() && !supported.front()->material();
  const Tried* material_rival = nullptr;
  if (best_immaterial) {
    for (const Tried* t : supported)
      if (t != supported.front() && compete(*supported.front(), *t) && t->material() &&
          t->fit.bic - supported.front()->fit.bic < tie_threshold_bic) {
        material_rival = t;
        break;
      }
  }
  if (best_immaterial && material_rival == nullptr) {
    notes.push_back(fmt::format(
        "the best candidate, {}, would change the prediction by only {:.4f} in τ/σ (RMS), "
        "below the {:.3f} that a fill-to-fill repeatability allows (or {:.3f} with ΔBIC ≤ {:g}), and the "
        "cell speed by {:.1f} %, within the drive's {:.0f} %: not named",
        supported.front()->candidate->id(), supported.front()->footprint, minimum_footprint, minimum_footprint_strong,
        strong_evidence_bic, 100 * supported.front()->speed_footprint, 100 * minimum_speed_footprint));
    for (auto* t : supported) t->supported = false;
    supported.clear();
  }

  ModelFit after = base;
  if (supported.empty()) {
    d.verdict = "none";
  } else {
    const Tried* best = supported.front();
    std::vector<const Tried*> ties;
    const auto best_alikes = best->candidate->look_alikes(v);
    auto alike = [&](const Tried* t) {
      const auto theirs = t->candidate->look_alikes(v);
      return std::find(best_alikes.begin(), best_alikes.end(), t->candidate->id()) != best_alikes.end() ||
             std::find(theirs.begin(), theirs.end(), best->candidate->id()) != theirs.end();
    };
    if (material_rival != nullptr) ties.push_back(material_rival);  // what makes the mismatch material
    for (const Tried* t : supported) {
      if (t == best || t == material_rival) continue;
      // A look-alike by the design ties however the two curve-level laws' shapes compare: the shapes
      // are ours, the design's blindness is the data's.
      if (alike(t)) {
        ties.push_back(t);
        continue;
      }
      if (!compete(*best, *t)) continue;  // a second effect (forward selection below), not a rival
      if (t->fit.bic - best->fit.bic >= tie_threshold_bic) continue;
      // A look-alike with more parameters that fits no better is the best one's law said at greater
      // length, not a rival explanation.
      if (t->fit.parameters > best->fit.parameters && t->fit.loglik < best->fit.loglik + 2) continue;
      ties.push_back(t);
    }
    after = best->fit;
    // The best one's look-alikes under this design are named with it whether or not they fit as
    // well: the design cannot show what would set them apart (cohesion's 1/σ at one normal stress),
    // so a better fit among them is a matter of our curve-level shapes, not of the data.
    std::vector<std::string> alike_ids;
    for (const auto& id : best_alikes) {
      if (const auto* c = find_candidate(id); c && !c->cannot_constrain(v)) alike_ids.push_back(id);
    }
    if (!ties.empty() || !alike_ids.empty()) {
      d.verdict = "unidentifiable";
      d.effects.push_back(best->candidate->id());
      std::vector<std::string> measures = {best->candidate->id() + ": " + best->candidate->separating_measurement()};
      auto add = [&](const Candidate* c) {
        if (std::find(d.effects.begin(), d.effects.end(), c->id()) != d.effects.end()) return;
        d.effects.push_back(c->id());
        measures.push_back(c->id() + ": " + c->separating_measurement());
      };
      for (const Tried* t : ties) add(t->candidate);
      for (const auto& id : alike_ids) add(find_candidate(id));
      // A look-alike of any of these that these data cannot even fit (softening at one moisture
      // without a thermometer, beside heating) is not excluded by them either: it is named with the
      // others, and why it could not be tested is said.
      for (std::size_t k = 0, named = d.effects.size(); k < named; ++k) {
        for (const auto& id : find_candidate(d.effects[k])->look_alikes(v)) {
          const auto* c = find_candidate(id);
          if (c == nullptr || std::find(d.effects.begin(), d.effects.end(), id) != d.effects.end()) continue;
          if (const auto why = c->cannot_constrain(v)) {
            add(c);
            notes.push_back(
                fmt::format("{} looks like {} here and cannot be tested on these data: {}", id, d.effects[k], *why));
          }
        }
      }
      d.separating_measurement = join(measures, "; ");
    } else {
      d.verdict = "effect";
      d.effects.push_back(best->candidate->id());
      // Forward selection: a second term must earn its place against the first.
      std::vector<std::pair<const Tried*, ModelFit>> earned;
      for (const Tried* t : supported) {
        if (t == best) continue;
        ModelFit f = fit_model(model, {best->fit.terms.front(), t->fit.terms.front()}, use, options);
        if (f.bic - best->fit.bic > name_threshold_bic) continue;
        f.heldout_rmse = heldout_rmse(model, f, folds, use, options);
        bool predicts_more = f.heldout_rmse < heldout_improvement * best->fit.heldout_rmse;
        // A term that moves the bed height is judged on the heights it was not shown.
        if (!predicts_more && model.fits_heights() && t->moves_height()) {
          const double best_height = best->height_heldout_mm > 0 ? best->height_heldout_mm : base_height_heldout;
          predicts_more = height_heldout_rmse(model, f, visit_folds, use, options) < heldout_improvement * best_height;
        }
        if (!predicts_more) continue;
        earned.emplace_back(t, std::move(f));
      }
      const auto chosen = std::min_element(earned.begin(), earned.end(),
                                           [](const auto& a, const auto& b) { return a.second.bic < b.second.bic; });
      if (chosen != earned.end()) {
        // The second effect, too, must stand clear of the laws that would explain the same residual
        // beside the first; when one comes within the tie threshold, neither is named.
        std::vector<std::string> rivals;
        for (const auto& [t, f] : earned)
          if (t != chosen->first && compete(*t, *chosen->first) && f.bic - chosen->second.bic < tie_threshold_bic)
            rivals.push_back(t->candidate->id());
        if (rivals.empty()) {
          d.effects.push_back(chosen->first->candidate->id());
          after = std::move(chosen->second);
        } else {
          notes.push_back(
              fmt::format("beside {}, a second effect earns its place, but {} and {} explain it alike: "
                          "neither is named",
                          best->candidate->id(), chosen->first->candidate->id(), join(rivals, ", ")));
        }
      }
    }
    laplace_intervals(model, after, use);
    std::size_t offset = 0;
    for (const auto& term : after.terms) {
      const auto variant = term.candidate->variants(v).at(term.variant);
      for (const auto& spec : variant.parameters) {
        d.parameters[spec.name] = {after.theta[offset], after.ci_low[offset], after.ci_high[offset], spec.unit};
        ++offset;
      }
    }
  }
  d.fit_after = summary(v, after, use);

  for (const auto& t : tried) {
    CandidateResult r;
    r.id = t.candidate->id();
    r.constrained = t.constrained;
    r.why_not = t.why_not;
    if (t.constrained) {
      r.delta_bic = t.delta_bic;
      r.heldout_rmse = t.fit.heldout_rmse;
      r.footprint = t.footprint;
      r.height_footprint_mm = t.height_footprint_mm;
      r.speed_footprint = t.speed_footprint;
      r.height_heldout_mm = t.height_heldout_mm;
      r.visit_heldout_rmse = t.visit_heldout;
      r.heldout_share = t.heldout_share;
      r.supported = t.supported;
      for (std::size_t j = 0; j < t.fit.theta.size(); ++j) r.parameters[t.fit.specs[j].name] = t.fit.theta[j];
    }
    d.candidates.push_back(std::move(r));
  }
  std::sort(d.candidates.begin(), d.candidates.end(), [](const CandidateResult& a, const CandidateResult& b) {
    if (a.constrained != b.constrained) return a.constrained;
    return a.delta_bic < b.delta_bic;
  });

  d.baseline = baseline.describe();
  d.baseline["calibration"] = {
      {"form", "τ/σ = a + b (τ/σ)_sim, one level a per simulated curve and one scale b (prior N(1, 0.3²))"},
      {"rationale",
       "a 2D strip calibrated by hand never meets the 3D bed's level exactly, and the paper's free "
       "parameters (μ, μ_rol, damping) move mostly the level; a calibration offset is not missing physics"},
      {"levels", base.gls.level},
      {"scale", base.gls.slope},
      {"visit_scatter_sd", base.noise.sigma_r},
      {"fill_scatter_sd", base.noise.tau_fill}};
  d.baseline["visits"] = v.size();
  d.baseline["visits_used"] = std::count(use.begin(), use.end(), 1);
  d.baseline["fills"] = v.fills;
  d.baseline["notes"] = notes;
  d.measured = v.ratio;
  d.visit_gamma_dot_per_s = v.gamma_dot_per_s;
  d.visit_log = v.log;
  d.visit_used = use;
  d.visit_axis = v.gamma_dot_per_s;
  if (d.mismatch) {
    for (const auto& a : where.axes) {
      if (a.axis != d.mismatch->axis) continue;
      d.axis_label = a.unit.empty() ? a.label : a.label + " (" + a.unit + ")";
    }
    const auto& ax = d.mismatch->axis;
    const std::map<std::string, const std::vector<double>*> columns_by_name = {{"gamma_dot_per_s", &v.gamma_dot_per_s},
                                                                               {"n_rpm", &v.n_rpm},
                                                                               {"sigma_Pa", &v.sigma_Pa},
                                                                               {"delta_mm", &v.delta_mm},
                                                                               {"moisture_pct", &v.moisture_pct},
                                                                               {"elapsed_s", &v.elapsed_s},
                                                                               {"strain", &v.strain}};
    if (const auto it = columns_by_name.find(ax); it != columns_by_name.end())
      d.visit_axis = *it->second;
    else if (v.channels.contains(ax))
      d.visit_axis = v.channels.at(ax);
    else if (ax == "leg")
      d.visit_axis.assign(v.leg.begin(), v.leg.end());
    else if (ax == "rep")
      d.visit_axis.assign(v.rep.begin(), v.rep.end());
  }
  d.predicted_before.resize(v.size());
  d.predicted_after.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    d.predicted_before[i] = base.gls.fitted[i];
    d.predicted_after[i] = after.gls.fitted[i];
  }

  // The paragraph.
  std::string text = fmt::format("{} visits in {} log{} ({} fill{} of the cell) against {} simulated curve{}. ",
                                 v.size(), v.logs, v.logs == 1 ? "" : "s", v.fills, v.fills == 1 ? "" : "s",
                                 baseline.curves(), baseline.curves() == 1 ? "" : "s");
  text += fmt::format("Calibrated, the simulation gives RMSE {:.4f} in τ/σ (R² {:.3f}). ", d.fit_before.rmse,
                      d.fit_before.r_squared);
  text +=
      d.mismatch ? d.mismatch->text + ". " : "The residuals show no structure along any axis beyond their scatter. ";
  if (d.verdict == "none") {
    text +=
        "No candidate effect earns its parameters (ΔBIC ≤ −14, a better held-out error and a footprint above the rig's "
        "repeatability): the calibrated "
        "simulation explains these recordings.";
  } else {
    std::vector<std::string> described;
    std::size_t offset = 0;
    for (const auto& term : after.terms) {
      const std::size_t k = term.candidate->variants(v).at(term.variant).parameters.size();
      const auto theta = std::span<const double>(after.theta).subspan(offset, k);
      const auto hw = half_widths(after);
      described.push_back(
          term.candidate->id() + " (" +
          term.candidate->describe(term.variant, theta, std::span<const double>(hw).subspan(offset, k)) + ")");
      offset += k;
    }
    if (d.verdict == "effect") {
      text += fmt::format("Named: {}. ", join(described, " and "));
    } else {
      text += fmt::format(
          "The best candidates fit about equally well and these data cannot tell them apart: {}. To "
          "separate them: {}. ",
          join(d.effects, ", "), d.separating_measurement);
    }
    text += fmt::format(
        "With it the RMSE is {:.4f} (R² {:.3f}; {:.4f} within fills against {:.4f}), the BIC lower by {:.1f}, "
        "the held-out RMSE {:.4f} against {:.4f}.",
        d.fit_after.rmse, d.fit_after.r_squared, d.fit_after.rmse_with_fill_offsets,
        d.fit_before.rmse_with_fill_offsets, d.fit_before.bic - d.fit_after.bic, d.fit_after.heldout_rmse,
        d.fit_before.heldout_rmse);
  }
  std::vector<std::string> unconstrained;
  for (const auto& t : tried)
    if (!t.constrained) unconstrained.push_back(t.candidate->id());
  if (!unconstrained.empty())
    text += fmt::format(" Not testable on these data: {} (see candidates).", join(unconstrained, ", "));
  d.text = text;
  return d;
}

}  // namespace rheo::diagnose
