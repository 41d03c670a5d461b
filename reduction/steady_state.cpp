#include "reduction/steady_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace rheo::reduction {
namespace {

// Prefix sums of a centred signal, so that every window's least-squares line, and the lag-1
// autocorrelation of the residuals about it, cost O(1): the reduction slides a window over every
// sample of every segment.
class LineFitSums {
 public:
  LineFitSums(std::span<const double> t_s, std::span<const double> y) : t0_(t_s.front()), y0_(y.front()) {
    const std::size_t n = t_s.size();
    // Every entry is written below: no zero-fill first (it was a fifth of the reduction's time).
    for (auto* sums : {&st_, &stt_, &sy_, &syy_, &sty_}) {
      *sums = std::make_unique_for_overwrite<double[]>(n + 1);
      (*sums)[0] = 0.0;
    }
    for (auto* sums : {&lag_yy_, &lag_ty_, &lag_tt_}) {
      *sums = std::make_unique_for_overwrite<double[]>(n);
      (*sums)[0] = 0.0;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double t = t_s[i] - t0_, v = y[i] - y0_;
      st_[i + 1] = st_[i] + t;
      stt_[i + 1] = stt_[i] + t * t;
      sy_[i + 1] = sy_[i] + v;
      syy_[i + 1] = syy_[i] + v * v;
      sty_[i + 1] = sty_[i] + t * v;
      if (i + 1 < n) {
        // Pairs (i, i+1): lag_*[k] sums the pairs that start before k.
        const double t1 = t_s[i + 1] - t0_, v1 = y[i + 1] - y0_;
        lag_yy_[i + 1] = lag_yy_[i] + v * v1;
        lag_ty_[i + 1] = lag_ty_[i] + t * v1 + v * t1;
        lag_tt_[i + 1] = lag_tt_[i] + t * t1;
      }
    }
  }

  WindowStats stats(std::size_t first, std::size_t end, double span_s) const {
    const double n = static_cast<double>(end - first);
    const double mt = (st_[end] - st_[first]) / n;
    const double my = (sy_[end] - sy_[first]) / n;
    const double var_t = (stt_[end] - stt_[first]) / n - mt * mt;
    const double var_y = std::max(0.0, (syy_[end] - syy_[first]) / n - my * my);
    const double cov = (sty_[end] - sty_[first]) / n - mt * my;
    WindowStats s;
    s.mean = my + y0_;
    if (!(var_t > 0) || n <= 2) {
      s.scatter = std::sqrt(var_y);
      return s;
    }
    const double slope = cov / var_t;
    const double intercept = my - slope * mt;
    s.drift = slope * span_s;
    const double sum_e2 = std::max(0.0, var_y - cov * cov / var_t) * n;
    s.scatter = std::sqrt(sum_e2 / (n - 2));  // unbiased: two parameters fitted

    // Σ e_i e_{i+1} over the window's pairs, e = y − a − b t expanded into the prefix sums.
    const std::size_t last = end - 1;
    const double pairs = n - 1;
    const double sum_y_lo = sy_[last] - sy_[first], sum_y_hi = sy_[end] - sy_[first + 1];
    const double sum_t_lo = st_[last] - st_[first], sum_t_hi = st_[end] - st_[first + 1];
    const double a = intercept, b = slope;
    const double sum_ee1 = (lag_yy_[last] - lag_yy_[first]) - a * (sum_y_lo + sum_y_hi) -
                           b * (lag_ty_[last] - lag_ty_[first]) + pairs * a * a + a * b * (sum_t_lo + sum_t_hi) +
                           b * b * (lag_tt_[last] - lag_tt_[first]);
    s.lag1 = sum_e2 > 0 && n > 3 ? std::clamp(sum_ee1 / sum_e2, -1.0, 1.0) : 0.0;
    // AR(1) residuals: Var(b) = s^2 / Sxx * (1 + r) / (1 - r), i.e. n_eff = n (1 - r) / (1 + r)
    // (e.g. Zwiers & von Storch 1995). r is kept in [0, max_lag1]: anticorrelation would claim more
    // than n independent samples, and r -> 1 would make every drift insignificant.
    // The lag-1 estimate of a short window is biased low, by about (1 + 3 r) / n with the mean
    // removed (Marriott & Pope 1954), and more with the trend removed too; uncorrected, the SE is
    // too small exactly where a stationary window drifts by chance.
    const double r = std::clamp(s.lag1 + (2 + 4 * std::max(0.0, s.lag1)) / n, 0.0, max_lag1);
    const double var_slope = (sum_e2 / (n - 2)) / (var_t * n) * (1 + r) / (1 - r);
    s.drift_se = std::sqrt(var_slope) * span_s;
    return s;
  }

  static constexpr double max_lag1 = 0.95;

 private:
  double t0_, y0_;
  std::unique_ptr<double[]> st_, stt_, sy_, syy_, sty_;  // n + 1 entries: sums of the first k samples
  std::unique_ptr<double[]> lag_yy_, lag_ty_, lag_tt_;   // n entries: sums of the pairs starting before k
};

struct Limits {
  double drift, scatter;
};

Limits limits_for(const WindowStats& s, const profile::SteadyState& c) {
  return {std::max(c.max_drift_N, c.max_drift_rel * std::abs(s.mean)),
          std::max(c.max_sd_N, c.max_sd_rel * std::abs(s.mean))};
}

// The criterion (the same as judge's, without the words): a drift counts only when it is both
// larger than the floor (a drift too small to matter to the lab) and significant against the
// noise: with coloured noise a fixed threshold either refuses stationary signals or accepts transients.
bool unsteady(const WindowStats& s, const profile::SteadyState& c) {
  const Limits lim = limits_for(s, c);
  if (s.scatter > lim.scatter) return true;
  const bool significant = c.drift_z <= 0 || std::abs(s.drift) > c.drift_z * s.drift_se;
  return std::abs(s.drift) > lim.drift && significant;
}

// Why a window is not steady, or nothing when it is.
std::optional<std::string> judge(const WindowStats& s, const std::string& name, const profile::SteadyState& c) {
  const Limits lim = limits_for(s, c);
  if (s.scatter > lim.scatter)
    return fmt::format("{} scatters {:.3f} N (SD about the trend) over the last {:.0f} s window (limit {:.3f} N)", name,
                       s.scatter, c.window_s, lim.scatter);
  const bool above_floor = std::abs(s.drift) > lim.drift;
  const bool significant = c.drift_z <= 0 || std::abs(s.drift) > c.drift_z * s.drift_se;
  if (above_floor && significant)
    return fmt::format(
        "{} drifts {:+.3f} N over the last {:.0f} s window (limit {:.3f} N; {:.1f} standard errors of the noise, limit "
        "{:g})",
        name, s.drift, c.window_s, lim.drift,
        s.drift_se > 0 ? std::abs(s.drift) / s.drift_se : std::numeric_limits<double>::infinity(), c.drift_z);
  return std::nullopt;
}

}  // namespace

std::optional<std::string> trailing_window_unsteady(std::span<const double> t_s,
                                                    const std::vector<std::span<const double>>& channels,
                                                    const std::vector<std::string>& channel_names,
                                                    const profile::SteadyState& criteria) {
  const std::size_t n = t_s.size();
  if (n < 3) return std::string("not enough samples yet");
  std::size_t first = n - 1;
  while (first > 0 && t_s[n - 1] - t_s[first - 1] <= criteria.window_s) --first;
  if (t_s[n - 1] - t_s[first] < 0.9 * criteria.window_s) return std::string("less than one window of samples yet");
  for (std::size_t c = 0; c < channels.size(); ++c)
    if (auto failure = judge(window_stats(t_s, channels[c], first, n), channel_names[c], criteria)) return failure;
  return std::nullopt;
}

WindowStats window_stats(std::span<const double> t_s, std::span<const double> y, std::size_t first, std::size_t end) {
  LineFitSums sums(t_s.subspan(first, end - first), y.subspan(first, end - first));
  return sums.stats(0, end - first, t_s[end - 1] - t_s[first]);
}

SteadyVerdict find_steady_window(std::span<const double> t_s, const std::vector<std::span<const double>>& channels,
                                 const std::vector<std::string>& channel_names, const profile::SteadyState& criteria) {
  SteadyVerdict verdict;
  const std::size_t n = t_s.size();
  const double length_s = n ? t_s[n - 1] - t_s[0] : 0.0;
  // A window of W seconds holds samples spanning W minus one sample interval.
  const double dt = n > 1 ? length_s / static_cast<double>(n - 1) : 0.0;
  const double needed_span = criteria.window_s - 0.5 * dt;
  if (n < 3 || length_s < needed_span) {
    verdict.reason = fmt::format("segment lasts {:.1f} s, shorter than the {:.1f} s steady-state window", length_s,
                                 criteria.window_s);
    return verdict;
  }
  std::vector<LineFitSums> sums;
  sums.reserve(channels.size());
  for (const auto& y : channels) sums.emplace_back(t_s, y);

  // Slide the trailing window end j over the segment and remember where the last unsteady
  // window ended. Only the samples after it are steady: every window that holds any of them
  // earlier was judged unsteady, so the culprit could be any of those samples.
  std::size_t start = 0;
  std::optional<std::size_t> last_bad_end;
  bool evaluated_any = false;
  // The last unsteady window's channel and statistics; its message is written once, at the end
  // (formatting one for every unsteady window was a fifth of the reduction's time).
  std::size_t last_bad_channel = 0;
  WindowStats last_bad_stats;
  for (std::size_t j = 0; j < n; ++j) {
    while (start < j && t_s[j] - t_s[start + 1] >= needed_span) ++start;
    const double span = t_s[j] - t_s[start];
    if (span < needed_span) continue;
    evaluated_any = true;
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const WindowStats stats = sums[c].stats(start, j + 1, span);
      if (unsteady(stats, criteria)) {
        last_bad_end = j;
        last_bad_channel = c;
        last_bad_stats = stats;
        break;
      }
    }
  }
  const std::string last_failure =
      last_bad_end ? judge(last_bad_stats, channel_names[last_bad_channel], criteria).value_or("") : std::string();
  if (!evaluated_any) {
    verdict.reason = "segment too short for one steady-state window";
    return verdict;
  }
  if (last_bad_end && *last_bad_end == n - 1) {
    verdict.reason = "never settles: " + last_failure;
    return verdict;
  }
  SteadyWindow w;
  w.first = last_bad_end ? *last_bad_end + 1 : 0;
  w.end = n;
  w.length_s = t_s[n - 1] - t_s[w.first];
  if (w.length_s < needed_span) {
    verdict.reason =
        fmt::format("settles too late: steady for only the last {:.1f} s, less than the {:.1f} s window ({})",
                    w.length_s, criteria.window_s, last_failure);
    return verdict;
  }
  verdict.window = w;
  return verdict;
}

}  // namespace rheo::reduction
