#include "diagnose/locate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <numeric>

namespace rheo::diagnose {
namespace {

struct Axis {
  std::string name, label, unit;
  std::vector<double> values;
  bool categorical = false;
};

std::vector<Axis> axes_of(const VisitColumns& v) {
  std::vector<Axis> a = {
      {"gamma_dot_per_s", "γ̇", "1/s", v.gamma_dot_per_s},
      {"n_rpm", "n", "rpm", v.n_rpm},
      {"sigma_Pa", "σ_n", "Pa", v.sigma_Pa},
      {"delta_mm", "δ", "mm", v.delta_mm},
      {"moisture_pct", "moisture", "%", v.moisture_pct},
      {"elapsed_s", "elapsed time", "s", v.elapsed_s},
      {"strain", "strain", "", v.strain},
  };
  std::vector<double> leg(v.leg.begin(), v.leg.end()), rep(v.rep.begin(), v.rep.end());
  a.push_back({"leg", "leg (0 up, 1 down)", "", leg, true});
  a.push_back({"rep", "repetition", "", rep, true});
  for (const auto& [name, values] : v.channels) a.push_back({name, name, "", values});
  return a;
}

// Bins along an axis: each distinct value when there are few, else quantile bins of about equal
// counts. Returns the bin of every used visit (-1 unused).
std::vector<int> bins_of(const std::vector<double>& x, const std::vector<char>& use, bool categorical,
                         std::size_t& count) {
  std::vector<double> used;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (use[i] && std::isfinite(x[i])) used.push_back(x[i]);
  std::vector<int> bin(x.size(), -1);
  const auto levels = distinct(used);
  count = 0;
  if (levels.size() < 2) return bin;
  std::vector<double> edges;  // upper edges
  if (categorical || levels.size() <= 8) {
    for (std::size_t k = 0; k + 1 < levels.size(); ++k) edges.push_back(0.5 * (levels[k] + levels[k + 1]));
  } else {
    std::sort(used.begin(), used.end());
    const std::size_t B = 6;
    for (std::size_t k = 1; k < B; ++k) edges.push_back(used[k * used.size() / B]);
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  }
  count = edges.size() + 1;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!use[i] || !std::isfinite(x[i])) continue;
    bin[i] = static_cast<int>(std::upper_bound(edges.begin(), edges.end(), x[i]) - edges.begin());
  }
  return bin;
}

// An axis that is (nearly) constant within every fill — normal stress, moisture, bed height,
// repetition — is tested on the fills' mean residuals, whose scatter includes the fill offsets;
// any other axis on the visits' residuals with each fill's offset removed.
bool between_fills(const std::vector<double>& x, const VisitColumns& v) {
  double lo = 1e300, hi = -1e300;
  for (double d : x)
    if (std::isfinite(d)) lo = std::min(lo, d), hi = std::max(hi, d);
  if (!(hi > lo)) return true;
  std::vector<double> flo(v.fills, 1e300), fhi(v.fills, -1e300);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(x[i])) continue;
    const auto f = static_cast<std::size_t>(v.fill[i]);
    flo[f] = std::min(flo[f], x[i]);
    fhi[f] = std::max(fhi[f], x[i]);
  }
  for (std::size_t f = 0; f < v.fills; ++f)
    if (fhi[f] > flo[f] && fhi[f] - flo[f] > 0.05 * (hi - lo)) return false;
  return true;
}

}  // namespace

Location locate(const VisitColumns& v, const ModelFit& baseline, const std::vector<char>& use) {
  Location out;
  const double sr2 = baseline.noise.sigma_r * baseline.noise.sigma_r;
  const double tau2 = baseline.noise.tau_fill * baseline.noise.tau_fill;
  std::vector<double> raw(v.size()), r(v.size()), w(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    raw[i] = v.ratio[i] - baseline.gls.fitted[i];
    r[i] = raw[i] - baseline.gls.fill_offset[static_cast<std::size_t>(v.fill[i])];
    w[i] = 1.0 / visit_variance(v, i, sr2);
  }
  // Fill-level units: weighted mean raw residual, its variance τ_f² + 1/Σw, and the axis' mean.
  std::vector<double> fill_sw(v.fills, 0), fill_swr(v.fills, 0);
  std::vector<char> fill_used(v.fills, 0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!use[i]) continue;
    const auto f = static_cast<std::size_t>(v.fill[i]);
    fill_sw[f] += w[i];
    fill_swr[f] += w[i] * raw[i];
    fill_used[f] = 1;
  }
  // The fill scatter that between-fill structure is judged against: the fills' spread about their
  // own log's mean (so that a difference between logs is not hidden by a baseline that let the
  // fill offsets absorb it), where two or more fills share a log; else the baseline's own.
  double fill_var = tau2;
  {
    std::vector<double> log_sum(v.logs, 0), log_n(v.logs, 0);
    std::vector<int> fill_log(v.fills, 0);
    for (std::size_t i = 0; i < v.size(); ++i) fill_log[v.fill[i]] = v.log[i];
    for (std::size_t f = 0; f < v.fills; ++f)
      if (fill_used[f]) log_sum[fill_log[f]] += fill_swr[f] / fill_sw[f], log_n[fill_log[f]] += 1;
    double ss = 0, visit_part = 0;
    std::size_t dof = 0, count = 0;
    for (std::size_t f = 0; f < v.fills; ++f) {
      if (!fill_used[f] || log_n[fill_log[f]] < 2) continue;
      const double m = fill_swr[f] / fill_sw[f] - log_sum[fill_log[f]] / log_n[fill_log[f]];
      ss += m * m * log_n[fill_log[f]] / (log_n[fill_log[f]] - 1);
      visit_part += 1.0 / fill_sw[f];
      ++count;
    }
    for (std::size_t k = 0; k < v.logs; ++k)
      if (log_n[k] >= 2) dof += static_cast<std::size_t>(log_n[k]) - 1;
    if (dof >= 2) fill_var = std::max(0.0, (ss - visit_part) / static_cast<double>(count));
  }
  for (const auto& axis : axes_of(v)) {
    const bool per_fill = between_fills(axis.values, v);
    // The units tested: visits, or fills.
    std::vector<double> ux, ur, uw;
    std::vector<char> uuse;
    if (per_fill) {
      std::vector<double> sx(v.fills, 0), sn(v.fills, 0);
      for (std::size_t i = 0; i < v.size(); ++i)
        if (use[i] && std::isfinite(axis.values[i])) sx[v.fill[i]] += axis.values[i], sn[v.fill[i]] += 1;
      for (std::size_t f = 0; f < v.fills; ++f) {
        if (!fill_used[f] || sn[f] == 0) continue;
        ux.push_back(sx[f] / sn[f]);
        ur.push_back(fill_swr[f] / fill_sw[f]);
        uw.push_back(1.0 / (fill_var + 1.0 / fill_sw[f]));
        uuse.push_back(1);
      }
    } else {
      ux = axis.values;
      ur = r;
      uw = w;
      uuse = use;
    }
    std::size_t B = 0;
    const auto bin = bins_of(ux, uuse, axis.categorical, B);
    if (B < 2) continue;
    std::vector<double> sw(B, 0), swr(B, 0), lo(B, 1e300), hi(B, -1e300);
    for (std::size_t i = 0; i < ux.size(); ++i) {
      if (bin[i] < 0) continue;
      const auto b = static_cast<std::size_t>(bin[i]);
      sw[b] += uw[i];
      swr[b] += uw[i] * ur[i];
      lo[b] = std::min(lo[b], ux[i]);
      hi[b] = std::max(hi[b], ux[i]);
    }
    // χ² of the bin means about the overall weighted mean, B − 1 degrees of freedom.
    const double SW = std::accumulate(sw.begin(), sw.end(), 0.0), SWR = std::accumulate(swr.begin(), swr.end(), 0.0);
    const double mean = SWR / SW;
    double chi2 = 0;
    for (std::size_t b = 0; b < B; ++b)
      if (sw[b] > 0) chi2 += sw[b] * std::pow(swr[b] / sw[b] - mean, 2);
    AxisTest t;
    t.axis = axis.name;
    t.label = axis.label;
    t.unit = axis.unit;
    t.bins = B;
    t.chi2 = chi2;
    t.p_value = boost::math::gamma_q(0.5 * static_cast<double>(B - 1), 0.5 * chi2);  // χ² upper tail
    // The run of neighbouring bins whose summed residual stands out most (a z-score).
    double best_z = 0;
    for (std::size_t a = 0; a < B; ++a) {
      double s = 0, ws = 0;
      for (std::size_t b = a; b < B; ++b) {
        s += swr[b] - mean * sw[b];
        ws += sw[b];
        if (ws <= 0) continue;
        const double z = std::abs(s) / std::sqrt(ws);
        if (z > best_z) {
          best_z = z;
          t.from = lo[a];
          t.to = hi[b];
          t.size = s / ws;
        }
      }
    }
    out.axes.push_back(t);
  }
  std::sort(out.axes.begin(), out.axes.end(),
            [](const AxisTest& a, const AxisTest& b) { return a.p_value < b.p_value; });
  if (!out.axes.empty() && out.axes.front().p_value * static_cast<double>(out.axes.size()) < 0.01) {
    const auto& t = out.axes.front();
    Mismatch m;
    m.axis = t.axis;
    m.from = t.from;
    m.to = t.to;
    m.size = t.size;
    m.p_value = t.p_value;
    auto num = [](double x) { return std::abs(x) >= 1000 ? fmt::format("{:.0f}", x) : fmt::format("{:.4g}", x); };
    const auto range = std::abs(t.to - t.from) <= 0.01 * std::max(std::abs(t.to), std::abs(t.from))
                           ? fmt::format("at {} ≈ {} {}", t.label, num(0.5 * (t.from + t.to)), t.unit)
                           : fmt::format("for {} from {} to {} {}", t.label, num(t.from), num(t.to), t.unit);
    const auto p = t.p_value < 1e-12 ? std::string("p < 1e-12") : fmt::format("p = {:.1e}", t.p_value);
    m.text = fmt::format("τ/σ is {} than the calibrated simulation by {:.3f} {} (structure along {}: {})",
                         t.size > 0 ? "higher" : "lower", std::abs(t.size), range, t.label, p);
    // Rate or speed: where both show structure and the bed heights differ, say which collapses.
    const AxisTest *g = nullptr, *n = nullptr;
    for (const auto& a : out.axes) {
      if (a.axis == "gamma_dot_per_s") g = &a;
      if (a.axis == "n_rpm") n = &a;
    }
    if (g && n && relative_span(v.delta_mm) > 0.1 && (g->p_value < 0.01 || n->p_value < 0.01)) {
      m.text += g->chi2 / static_cast<double>(g->bins - 1) >= n->chi2 / static_cast<double>(n->bins - 1)
                    ? "; it collapses on γ̇, not on n"
                    : "; it collapses on n, not on γ̇";
    }
    out.mismatch = m;
  }
  return out;
}

}  // namespace rheo::diagnose
