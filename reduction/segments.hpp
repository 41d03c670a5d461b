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
  int rep = 0;               // 1-based repetition of this (phase, setpoint)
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

bool same_setpoint(double a_rpm, double b_rpm, double speed_resolution_rpm);

const char* to_string(Leg leg);

}  // namespace rheo::reduction
