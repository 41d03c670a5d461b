#include "reduction/reduce.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace rheo::reduction {
namespace {

ChannelMean mean_sd(std::span<const double> v, std::size_t first, std::size_t end) {
  const Summary s = mean_and_sd(v.subspan(first, end - first));
  return {s.mean, s.sd};
}

std::string describe(const std::string& source, const SegmentResult& s) {
  return fmt::format("{}: {} segment at {:g} rpm (rep {}, rows {}-{}, t = {:.1f}-{:.1f} s)", source,
                     to_string(s.segment.phase), s.segment.setpoint_rpm, s.segment.rep, s.segment.first_row + 1,
                     s.segment.end_row, s.t_begin_s, s.t_end_s);
}

}  // namespace

SegmentResult analyse_segment(const SegmentRows& rows, const Segment& seg, const profile::SteadyState& criteria) {
  SegmentResult r;
  r.segment = seg;
  const std::size_t n = seg.rows();
  r.t_begin_s = rows.t_s[0];
  r.t_end_s = rows.t_s[n - 1];
  const std::vector<std::span<const double>> watched = {rows.Fn_N.first(n), rows.Ft_N.first(n)};
  SteadyVerdict verdict = find_steady_window(rows.t_s.first(n), watched, {"Fn_N", "Ft_N"}, criteria);
  if (!verdict.window) {
    r.unsteady_reason = verdict.reason;
    return r;
  }
  r.steady = verdict.window;
  const std::size_t a = verdict.window->first, b = verdict.window->end;
  r.steady_begin_s = rows.t_s[a];
  r.Fn_N = mean_sd(rows.Fn_N, a, b);
  r.Ft_N = mean_sd(rows.Ft_N, a, b);
  r.delta_mm = mean_sd(rows.delta_mm, a, b);
  r.n_rpm = mean_sd(rows.n_rpm, a, b);
  return r;
}

const char* to_string(forcelog::Phase phase) {
  switch (phase) {
    case forcelog::Phase::work:
      return "work";
    case forcelog::Phase::tare:
      return "tare";
    case forcelog::Phase::idle:
      return "idle";
  }
  return "?";
}

LogReduction reduce_log(const forcelog::ForceLog& log, const profile::RigProfile& rig, const ReduceOptions& options) {
  LogReduction out;
  out.source = log.source;
  out.rig = rig.id;
  out.material = log.material;
  out.moisture_pct = log.moisture_pct;

  for (const Segment& seg : split_segments(log, rig.speed.resolution_rpm)) {
    if (seg.phase == forcelog::Phase::idle) continue;
    const auto from = [&](const std::vector<double>& column) {
      return std::span<const double>(column).subspan(seg.first_row, seg.rows());
    };
    const SegmentRows rows{from(log.t_s), from(log.Fn_N), from(log.Ft_N), from(log.delta_mm), from(log.n_rpm)};
    out.segments.push_back(analyse_segment(rows, seg, rig.steady_state));
  }
  reduce_segments(out, rig, options);
  return out;
}

void reduce_segments(LogReduction& out, const profile::RigProfile& rig, const ReduceOptions& options) {
  std::vector<std::string> unsteady;
  TareTable tares(rig.speed.resolution_rpm);
  for (const auto& s : out.segments) {
    if (!s.steady) {
      unsteady.push_back(describe(out.source, s) + ": " + s.unsteady_reason);
      continue;
    }
    if (s.segment.phase == forcelog::Phase::tare)
      tares.add(s.segment.setpoint_rpm, s.segment.rep, s.Fn_N.mean, s.Ft_N.mean, s.segment.leg,
                0.5 * (s.steady_begin_s + s.t_end_s));
  }
  if (!unsteady.empty()) {
    if (!options.skip_unsteady) {
      std::string msg = fmt::format("{} segment(s) never reach steady state (use --skip-unsteady to leave them out):",
                                    unsteady.size());
      for (const auto& u : unsteady) msg += "\n  " + u;
      throw std::runtime_error(msg);
    }
    for (const auto& u : unsteady) out.warnings.push_back("left out, unsteady: " + u);
  }

  std::map<long long, std::vector<const SegmentResult*>> work_by_setpoint;
  for (const auto& s : out.segments) {
    if (s.segment.phase != forcelog::Phase::work || !s.steady) continue;
    work_by_setpoint[std::llround(s.segment.setpoint_rpm / rig.speed.resolution_rpm)].push_back(&s);
  }
  if (work_by_setpoint.empty()) throw std::runtime_error(out.source + ": no steady work segment to reduce");
  if (tares.points().empty())
    throw std::runtime_error(out.source + ": no steady tare segment (plate lifted) to correct with");

  for (const auto& [key, segs] : work_by_setpoint) {
    const double setpoint = segs.front()->segment.setpoint_rpm;
    TareMatch tare;
    try {
      tare = tares.match(setpoint);
    } catch (const std::domain_error& e) {
      throw std::runtime_error(
          fmt::format("{}: cannot correct the work segments at {:g} rpm: {}", out.source, setpoint, e.what()));
    }
    if (tare.interpolated)
      out.warnings.push_back(fmt::format("{}: no tare at {:g} rpm; interpolated between the tares at {:g} and {:g} rpm",
                                         out.source, setpoint, tare.lower_rpm, tare.upper_rpm));
    SetpointPoint point;
    point.source = out.source;
    point.material = out.material;
    point.moisture_pct = out.moisture_pct;
    point.setpoint_rpm = setpoint;
    point.tare = tare;
    std::vector<double> gd, tau, sigma, ratio, delta, steady;
    std::set<std::string> equations;
    for (const SegmentResult* s : segs) {
      const TareMatch rep_tare = tares.match(setpoint, s->segment.rep, s->segment.leg);
      CellReadings readings{s->Fn_N.mean, s->Ft_N.mean, rep_tare.Fn_N, rep_tare.Ft_N, s->delta_mm.mean, s->n_rpm.mean};
      RepetitionPoint rp;
      rp.setpoint_rpm = setpoint;
      rp.rep = s->segment.rep;
      rp.stresses = cell_stresses(rig.geometry, readings);
      rp.ratio = rp.stresses.tau_Pa / rp.stresses.sigma_Pa;
      rp.steady_s = s->t_end_s - s->steady_begin_s;
      rp.tare = rep_tare;
      rp.segment_index = static_cast<std::size_t>(s - out.segments.data());
      if (rp.stresses.sigma_Pa <= 0)
        out.warnings.push_back(describe(out.source, *s) +
                               fmt::format(": normal stress {:.1f} Pa is not positive", rp.stresses.sigma_Pa));
      gd.push_back(rp.stresses.gamma_dot_per_s);
      tau.push_back(rp.stresses.tau_Pa);
      sigma.push_back(rp.stresses.sigma_Pa);
      ratio.push_back(rp.ratio);
      delta.push_back(s->delta_mm.mean);
      steady.push_back(rp.steady_s);
      equations.insert(to_string(rp.stresses.equation));
      out.repetitions.push_back(rp);
    }
    point.gamma_dot_per_s = summarize(gd);
    point.tau_Pa = summarize(tau);
    point.sigma_Pa = summarize(sigma);
    point.ratio = summarize(ratio);
    point.bed_height_mm = summarize(delta);
    point.steady_s = summarize(steady).mean;
    point.steady_min_s = *std::min_element(steady.begin(), steady.end());
    point.equation = equations.size() == 1 ? *equations.begin() : "Eq. 1/Eq. 2";
    if (segs.size() < 2)
      out.warnings.push_back(
          fmt::format("{}: only one repetition at {:g} rpm: no SD or confidence interval", out.source, setpoint));
    out.points.push_back(point);
  }
}

Reduction reduce_logs(const std::vector<forcelog::ForceLog>& logs, const std::vector<profile::RigProfile>& rigs,
                      const ReduceOptions& options) {
  if (logs.size() != rigs.size()) throw std::invalid_argument("reduce_logs: one rig profile per log");
  std::vector<LogReduction> reduced;
  for (std::size_t i = 0; i < logs.size(); ++i) reduced.push_back(reduce_log(logs[i], rigs[i], options));
  return compare_logs(std::move(reduced), rigs);
}

Reduction compare_logs(std::vector<LogReduction> logs, const std::vector<profile::RigProfile>& rigs) {
  if (logs.size() != rigs.size()) throw std::invalid_argument("compare_logs: one rig profile per log");
  Reduction out;
  out.logs = std::move(logs);
  if (out.logs.size() < 2) return out;

  // Setpoints are compared at the coarsest resolution of the rigs involved.
  double resolution = 0;
  for (const auto& r : rigs) resolution = std::max(resolution, r.speed.resolution_rpm);
  std::map<long long, std::pair<std::vector<std::vector<double>>, std::vector<std::vector<double>>>> groups;
  for (std::size_t i = 0; i < out.logs.size(); ++i) {
    for (const auto& rp : out.logs[i].repetitions) {
      auto& [tau_groups, ratio_groups] = groups[std::llround(rp.setpoint_rpm / resolution)];
      tau_groups.resize(out.logs.size());
      ratio_groups.resize(out.logs.size());
      tau_groups[i].push_back(rp.stresses.tau_Pa);
      ratio_groups[i].push_back(rp.ratio);
    }
  }
  for (const auto& [key, g] : groups) {
    AnovaRow row;
    row.setpoint_rpm = static_cast<double>(key) * resolution;
    row.tau = one_way_anova(g.first);
    row.ratio = one_way_anova(g.second);
    if (!row.tau) continue;
    out.anova.push_back(row);
    for (auto& lr : out.logs)
      for (auto& p : lr.points)
        if (std::llround(p.setpoint_rpm / resolution) == key) {
          p.anova_p_tau = row.tau->p_value;
          if (row.ratio) p.anova_p_ratio = row.ratio->p_value;
        }
  }
  return out;
}

}  // namespace rheo::reduction
