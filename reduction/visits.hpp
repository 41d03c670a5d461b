#pragma once
// Visit-level reduction: one row per visit of a setpoint (one work segment with its steady window
// and its tare), keeping everything the diagnosis needs to look for structure along the axes a
// test has — time, strain, leg, repetition, every extra channel — rather than only the per-speed
// means of reduce.hpp.
#include <cstddef>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "forcelog/force_log.hpp"
#include "profile/rig_profile.hpp"
#include "reduction/reduce.hpp"

namespace rheo::reduction {

// Mean and SD over the steady window, and the standard error of the mean corrected for the
// window's autocorrelation (AR(1): n_eff = n (1 - r1) / (1 + r1)).
struct WindowChannel {
  double mean = 0;
  double sd = 0;
  double se = 0;
  std::size_t samples = 0;
  double lag1 = 0;  // r1: lag-1 autocorrelation about the mean, as measured (before the bias correction the SE uses)
};

// Leg is declared in reduction/segments.hpp (the segments carry it), with to_string(Leg).

// A tare recorded at some time, as it was read (not matched).
struct RecordedTare {
  double setpoint_rpm = 0;
  int rep = 0;
  double t_mid_s = 0;  // centre of its steady window
  double Fn_N = 0;
  double Ft_N = 0;
  Leg leg = Leg::single;  // last, so that aggregate initialisers written before it still mean the same
};

struct Visit {
  std::string log;                     // the log's source (file)
  std::size_t log_index = 0;           // position in the list of logs given
  std::optional<double> moisture_pct;  // the log's metadata
  double setpoint_rpm = 0;
  int rep = 0;  // 1-based repetition (fill of the cell)
  Leg leg = Leg::single;
  int visit_in_leg = 0;           // 0-based order of this visit within its leg
  std::size_t segment_index = 0;  // into LogReduction::segments

  double t_begin_s = 0;  // steady window, log time
  double t_end_s = 0;
  double t_mid_s = 0;
  double elapsed_s = 0;      // t_mid_s - time of the log's first row
  double strain = 0;         // nominal shear strain run since the log's first row, ∫ γ̇ dt (work rows), at t_mid_s
  double strain_window = 0;  // of which within the steady window

  WindowChannel Fn_N, Ft_N, delta_mm, n_rpm;
  std::map<std::string, WindowChannel> extra;  // temp_c, drive_current_a, drive_freq_hz, rh_pct, any numeric extra
  double Ft_variance_N2 = 0;                   // variance of F_t about its window mean
  double Ft_dominant_hz = 0;    // frequency of the periodogram peak of F_t standing highest above its AR(1) noise
                                // background (0 = none stands out; see dominant_frequency)
  double Ft_peak_to_noise = 0;  // that peak's height over the background

  TareMatch tare;                           // the tare matched (as reduce_log matched it)
  double tare_t_mid_s = 0;                  // centre time of the matched tare(s) (mean when several)
  std::optional<RecordedTare> tare_before;  // nearest tare at this setpoint recorded before the window
  std::optional<RecordedTare> tare_after;   // ... and after it

  // Eqs. 1-4 on the window means with the matched tare, and the ratio's standard error from the
  // window SEs of F_n and F_t (propagated through Eqs. 1-3, the two means taken as independent;
  // the tare's own uncertainty is not included).
  CellStresses stresses;
  double ratio = 0;
  double ratio_se = 0;
  double steady_s = 0;
};

struct VisitTable {
  std::vector<Visit> visits;  // in log order, then time order
  std::vector<std::string> warnings;
};

// The visits of one log (log_index labels them), from its reduction. Extra columns that are not
// numeric throughout are left out, with a message in `warnings` when given. Throws
// std::runtime_error naming the log, row and column when Eq. 4 cannot be evaluated on a work row.
std::vector<Visit> visits_of(const forcelog::ForceLog& log, const LogReduction& reduced, const profile::RigProfile& rig,
                             std::size_t log_index = 0, std::vector<std::string>* warnings = nullptr);

// Reduces each log and returns all its visits.
VisitTable reduce_visits(const std::vector<forcelog::ForceLog>& logs, const std::vector<profile::RigProfile>& rigs,
                         const ReduceOptions& options = {});

// The building blocks, for tests and the diagnosis.
WindowChannel window_channel(std::span<const double> y);

struct SpectralPeak {
  double frequency_hz = 0;   // 0 when no peak stands out of the noise
  double peak_to_noise = 0;  // periodogram ordinate over the fitted noise background's mean there
};
// The periodogram peak of y (uniformly sampled at sample_rate_hz, line removed, Hann window) that
// stands highest above the AR(1) noise background fitted to y (Mann & Lees 1996); it "stands
// out" above the level that noise alone reaches with probability 0.001 over the whole periodogram.
SpectralPeak dominant_frequency(std::span<const double> y, double sample_rate_hz);

}  // namespace rheo::reduction
