#pragma once
// The reduction of recorded force logs: segments -> steady windows -> per-segment means ->
// tare matching -> Eqs. 1-4 per repetition -> statistics per setpoint -> ANOVA across logs.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "forcelog/force_log.hpp"
#include "profile/rig_profile.hpp"
#include "reduction/equations.hpp"
#include "reduction/segments.hpp"
#include "reduction/statistics.hpp"
#include "reduction/steady_state.hpp"
#include "reduction/tare.hpp"

namespace rheo::reduction {

struct ReduceOptions {
  // A segment that never settles is an error by default; with this set it is left out of the
  // statistics and reported in `warnings` (never silently).
  bool skip_unsteady = false;
};

struct ChannelMean {
  double mean = 0;
  double sd = 0;
};

struct SegmentResult {
  Segment segment;
  double t_begin_s = 0;  // whole segment
  double t_end_s = 0;
  std::optional<SteadyWindow> steady;  // in rows relative to segment.first_row
  double steady_begin_s = 0;
  std::string unsteady_reason;
  ChannelMean Fn_N, Ft_N, delta_mm, n_rpm;  // over the steady window
};

// One work segment reduced with its tare: one repetition at one setpoint.
struct RepetitionPoint {
  double setpoint_rpm = 0;
  int rep = 0;
  CellStresses stresses;
  double ratio = 0;  // τ / σ_n
  double steady_s = 0;
  TareMatch tare;
  std::size_t segment_index = 0;  // into LogReduction::segments
};

struct SetpointPoint {
  std::string source;
  std::string material;
  std::optional<double> moisture_pct;
  double setpoint_rpm = 0;
  Summary gamma_dot_per_s, tau_Pa, sigma_Pa, ratio, bed_height_mm;
  double steady_s = 0;  // mean length of the steady windows used
  double steady_min_s = 0;
  TareMatch tare;                     // mean tare at this setpoint (each repetition uses its own where it has one)
  std::string equation;               // "Eq. 1", "Eq. 2", or "Eq. 1/Eq. 2" when repetitions differ
  std::optional<double> anova_p_tau;  // across logs at this setpoint
  std::optional<double> anova_p_ratio;
};

struct LogReduction {
  std::string source;
  std::string rig;
  std::string material;
  std::optional<double> moisture_pct;
  std::vector<SegmentResult> segments;
  std::vector<RepetitionPoint> repetitions;
  std::vector<SetpointPoint> points;  // sorted by setpoint
  std::vector<std::string> warnings;
};

struct AnovaRow {
  double setpoint_rpm = 0;
  std::optional<AnovaResult> tau, ratio;
};

struct Reduction {
  std::vector<LogReduction> logs;
  std::vector<AnovaRow> anova;  // filled when two or more logs are reduced together
};

// Throws std::runtime_error naming the log and the segment(s) when the log cannot be reduced
// (a work segment that never settles without skip_unsteady, a tare that cannot be bracketed,
// no work segments at all).
LogReduction reduce_log(const forcelog::ForceLog& log, const profile::RigProfile& rig,
                        const ReduceOptions& options = {});

// Reduces each log and, across logs (moisture levels), runs a one-way ANOVA of τ and τ/σ_n at
// every setpoint that two or more logs share.
Reduction reduce_logs(const std::vector<forcelog::ForceLog>& logs, const std::vector<profile::RigProfile>& rigs,
                      const ReduceOptions& options = {});

// The across-logs half of reduce_logs, for logs reduced one by one (e.g. in one pass each,
// reduction/stream.hpp): the ANOVA rows, and each point's p-values. One rig per log.
Reduction compare_logs(std::vector<LogReduction> logs, const std::vector<profile::RigProfile>& rigs);

const char* to_string(forcelog::Phase phase);

// reduce_log's two halves, for a reduction that sees the rows once, a block at a time
// (reduction/stream.hpp). The rows of one segment: index 0 is the segment's first row.
struct SegmentRows {
  std::span<const double> t_s, Fn_N, Ft_N, delta_mm, n_rpm;
};
// The steady window and channel means of one work or tare segment.
SegmentResult analyse_segment(const SegmentRows& rows, const Segment& segment, const profile::SteadyState& criteria);
// Everything after the segments: `out` has source, rig, material, moisture and every work and tare
// segment's analysis in file order; adds the tares, Eqs. 1-4, the statistics and the warnings.
// Throws as reduce_log does.
void reduce_segments(LogReduction& out, const profile::RigProfile& rig, const ReduceOptions& options);

}  // namespace rheo::reduction
