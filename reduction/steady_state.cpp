#include "reduction/steady_state.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace rheo::reduction {
namespace {

// Prefix sums of a centred signal, so that every window's least-squares line costs O(1).
class LineFitSums {
 public:
  LineFitSums(std::span<const double> t_s, std::span<const double> y) : t0_(t_s.front()), y0_(y.front()) {
    const std::size_t n = t_s.size();
    st_.assign(n + 1, 0.0);
    stt_.assign(n + 1, 0.0);
    sy_.assign(n + 1, 0.0);
    syy_.assign(n + 1, 0.0);
    sty_.assign(n + 1, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const double t = t_s[i] - t0_, v = y[i] - y0_;
      st_[i + 1] = st_[i] + t;
      stt_[i + 1] = stt_[i] + t * t;
      sy_[i + 1] = sy_[i] + v;
      syy_[i + 1] = syy_[i] + v * v;
      sty_[i + 1] = sty_[i] + t * v;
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
    if (var_t > 0 && n > 2) {
      const double slope = cov / var_t;
      s.drift = slope * span_s;
      const double residual = std::max(0.0, var_y - cov * cov / var_t);
      s.scatter = std::sqrt(residual * n / (n - 2));  // unbiased: two parameters fitted
    } else {
      s.scatter = std::sqrt(var_y);
    }
    return s;
  }

 private:
  double t0_, y0_;
  std::vector<double> st_, stt_, sy_, syy_, sty_;
};

struct Limits {
  double drift, scatter;
};

Limits limits_for(const WindowStats& s, const profile::SteadyState& c) {
  return {std::max(c.max_drift_N, c.max_drift_rel * std::abs(s.mean)),
          std::max(c.max_sd_N, c.max_sd_rel * std::abs(s.mean))};
}

bool unsteady(const WindowStats& s, const profile::SteadyState& c) {
  const Limits lim = limits_for(s, c);
  return s.scatter > lim.scatter || std::abs(s.drift) > lim.drift;
}

// Why a window is not steady, or nothing when it is.
std::optional<std::string> judge(const WindowStats& s, const std::string& name, const profile::SteadyState& c) {
  const Limits lim = limits_for(s, c);
  if (s.scatter > lim.scatter)
    return fmt::format("{} scatters {:.3f} N (SD about the trend) over the last {:.0f} s window (limit {:.3f} N)", name,
                       s.scatter, c.window_s, lim.scatter);
  if (std::abs(s.drift) > lim.drift)
    return fmt::format("{} drifts {:+.3f} N over the last {:.0f} s window (limit {:.3f} N)", name, s.drift, c.window_s,
                       lim.drift);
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
    verdict.reason = fmt::format("settles too late: steady for only the last {:.1f} s, less than the {:.1f} s window ({})",
                                 w.length_s, criteria.window_s, last_failure);
    return verdict;
  }
  verdict.window = w;
  return verdict;
}

}  // namespace rheo::reduction
