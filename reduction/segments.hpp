#pragma once
// Splitting a force log into segments: maximal runs of rows with the same phase and setpoint
// (rheo-forcelog/1, "Meaning").
#include <cstddef>
#include <vector>

#include "forcelog/force_log.hpp"

namespace rheo::reduction {

// Direction of the speed sequence at a visit. A leg is a maximal strictly monotonic run of the
// setpoints of one phase within one repetition; the turning point of an up-down sweep belongs to
// the leg that reached it. `single` is a leg of one visit with nothing before it to give it a
// direction (a one-speed repetition).
enum class Leg { up, down, single };

struct Segment {
  forcelog::Phase phase = forcelog::Phase::idle;
  double setpoint_rpm = 0;
  int rep = 0;                // 1-based repetition of this (phase, setpoint)
  std::size_t first_row = 0;  // [first_row, end_row)
  std::size_t end_row = 0;
  // Work and tare segments only (idle: single, 0, 0).
  Leg leg = Leg::single;
  int leg_number = 0;    // 0-based leg within (phase, rep)
  int visit_in_leg = 0;  // 0-based order within the leg
  std::size_t rows() const { return end_row - first_row; }
};

// Segments in file order. The setpoint is `setpoint_rpm` where the log has it, otherwise n_rpm
// rounded to the profile's speed resolution; a measured speed (speed_source: measured) only
// starts a new segment when it moves more than one resolution step from the current setpoint,
// so that speed noise near a rounding boundary does not split a dwell. Repetitions come from the
// `rep` column. Without it, each phase's segments are cut into legs and a repetition is a run of
// legs that does not go the same way twice: an up-only plan gives one repetition per visit of a
// setpoint (the spec's "repeated visits ... are repetitions"), and an up-down sweep keeps its way
// down in the repetition of its way up instead of counting it as the next fill of the cell.
std::vector<Segment> split_segments(const forcelog::ForceLog& log, double speed_resolution_rpm);

// The first half of split_segments, a row at a time, for a caller that sees the rows once and in
// order (the streaming reduction): where each segment ends. Reps and legs are not known yet
// (Segment::rep is the `rep` column's value, 0 without it); assign_legs gives them.
class SegmentSplitter {
 public:
  SegmentSplitter(double speed_resolution_rpm, bool has_setpoint, bool has_rep, bool speed_is_measured);
  // Row `row` of the log (rows 0, 1, 2 ... in turn); setpoint_rpm and rep are ignored when the log
  // has no such column. True when the row starts a new segment: the one before it is then `done`.
  bool add(std::size_t row, forcelog::Phase phase, double n_rpm, double setpoint_rpm, int rep, Segment& done);
  // After the last of `rows` rows: true, with the last segment in `done`, unless there were none.
  bool finish(std::size_t rows, Segment& done);
  // The segment the rows given so far belong to.
  const Segment& current() const { return current_; }

 private:
  double rounded(double rpm) const;
  double resolution_rpm_;
  bool has_setpoint_, has_rep_, speed_is_measured_;
  bool started_ = false;
  Segment current_;
  int current_rep_ = 0;
};

// The second half: legs and, without a `rep` column, repetitions, over all segments in file order.
void assign_legs(std::vector<Segment>& segments, double speed_resolution_rpm, bool has_rep);

bool same_setpoint(double a_rpm, double b_rpm, double speed_resolution_rpm);

const char* to_string(Leg leg);

}  // namespace rheo::reduction
