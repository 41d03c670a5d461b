#pragma once
// The objective steady-state detector: a trailing window is steady when, for each watched channel,
// the scatter about the least-squares line is below max(absolute, relative * |mean|), and the
// line's drift across the window is not both above max(absolute, relative * |mean|) and
// significant against the noise (|drift| > drift_z standard errors, the SE corrected for the
// residuals' lag-1 autocorrelation, because recorded forces carry coloured noise) (profile
// [steady_state]). The paper waited "about a minute" per speed until F_n and F_t were steady; this
// makes that judgement reproducible.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "profile/rig_profile.hpp"

namespace rheo::reduction {

struct WindowStats {
  double mean = 0;
  double drift = 0;     // slope * window length: change across the window by the LSQ line
  double scatter = 0;   // SD of the residuals about the LSQ line
  double lag1 = 0;      // lag-1 autocorrelation of those residuals
  double drift_se = 0;  // standard error of `drift`, corrected for lag1 (AR(1): n_eff = n (1 - r) / (1 + r))
};

struct SteadyWindow {
  std::size_t first = 0;  // index into the segment's samples; [first, end)
  std::size_t end = 0;
  double length_s = 0;
};

struct SteadyVerdict {
  std::optional<SteadyWindow> window;  // empty: the segment never settled
  std::string reason;                  // why not, in the lab's words, when empty
};

// Least-squares statistics of y(t) over [first, end).
WindowStats window_stats(std::span<const double> t_s, std::span<const double> y, std::size_t first, std::size_t end);

// Finds the steady window of one segment: the samples after the last unsteady trailing window
// of `criteria.window_s`, to the end of the segment; refused when that is shorter than a window. `channels` are the
// signals that must all be steady (F_n and F_t), with names for the messages.
SteadyVerdict find_steady_window(std::span<const double> t_s, const std::vector<std::span<const double>>& channels,
                                 const std::vector<std::string>& channel_names, const profile::SteadyState& criteria);

// The live form of the same criterion: is the trailing window of these samples steady? Returns
// why not, or nothing when it is. A run engine calls it as samples arrive.
std::optional<std::string> trailing_window_unsteady(std::span<const double> t_s,
                                                    const std::vector<std::span<const double>>& channels,
                                                    const std::vector<std::string>& channel_names,
                                                    const profile::SteadyState& criteria);

}  // namespace rheo::reduction
