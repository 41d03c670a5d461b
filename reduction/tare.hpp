#pragma once
// Tare matching: the seal-friction readings f_n, f_t recorded with the plate lifted, matched to a
// work segment's setpoint (rheo-forcelog/1, "Meaning"; paper Eqs. 1-3).
#include <optional>
#include <string>
#include <vector>

#include "reduction/segments.hpp"

namespace rheo::reduction {

struct TareReading {
  int rep = 0;
  double Fn_N = 0;
  double Ft_N = 0;
  Leg leg = Leg::single;  // of the tare sweep, so that the way down is corrected by the way down's tare
  double t_mid_s = 0;     // centre of its steady window
};

struct TarePoint {
  double setpoint_rpm = 0;
  double Fn_N = 0;  // mean over the tare segments at this setpoint
  double Ft_N = 0;
  std::vector<TareReading> readings;  // one per tare segment
};

struct TareMatch {
  double Fn_N = 0;
  double Ft_N = 0;
  bool same_repetition = false;  // the tare of the same repetition was used
  bool interpolated = false;
  double lower_rpm = 0;  // the tares used (equal when not interpolated)
  double upper_rpm = 0;
  double t_mid_s = 0;  // centre time of the tare(s) used (the mean when several)
};

class TareTable {
 public:
  // Records one tare segment; segments that share a setpoint (within half the speed
  // resolution) are kept together.
  void add(double setpoint_rpm, int rep, double Fn_N, double Ft_N, Leg leg = Leg::single, double t_mid_s = 0);
  // The tare for a work segment: the tare of the same repetition at the same setpoint where it
  // exists (so that each repetition is an independent measurement, tare included), and of the
  // same leg where the repetition has several at that setpoint (an up-down sweep); else the mean
  // of the tares at that setpoint; else linear interpolation between the mean tares on either
  // side (flagged). Throws std::domain_error when the setpoint cannot be bracketed, saying which
  // tares exist.
  TareMatch match(double setpoint_rpm, int rep = 0, std::optional<Leg> leg = std::nullopt) const;
  const std::vector<TarePoint>& points() const { return points_; }
  explicit TareTable(double speed_resolution_rpm) : resolution_rpm_(speed_resolution_rpm) {}

 private:
  double resolution_rpm_;
  std::vector<TarePoint> points_;  // sorted by setpoint
};

}  // namespace rheo::reduction
