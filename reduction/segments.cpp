#include "reduction/segments.hpp"

#include <cmath>
#include <map>
#include <set>
#include <utility>

namespace rheo::reduction {

const char* to_string(Leg leg) {
  switch (leg) {
    case Leg::up: return "up";
    case Leg::down: return "down";
    case Leg::single: return "single";
  }
  return "?";
}

bool same_setpoint(double a_rpm, double b_rpm, double speed_resolution_rpm) {
  return std::abs(a_rpm - b_rpm) < 0.5 * speed_resolution_rpm;
}

std::vector<Segment> split_segments(const forcelog::ForceLog& log, double speed_resolution_rpm) {
  std::vector<Segment> segments;
  const std::size_t n = log.rows();
  if (n == 0) return segments;
  const bool has_setpoint = !log.setpoint_rpm.empty();
  const bool has_rep = !log.rep.empty();
  auto rounded = [&](double rpm) { return std::round(rpm / speed_resolution_rpm) * speed_resolution_rpm; };
  auto setpoint_of = [&](std::size_t i, double current) {
    if (has_setpoint) return log.setpoint_rpm[i];
    const double r = rounded(log.n_rpm[i]);
    if (log.speed_is_measured && std::abs(log.n_rpm[i] - current) <= speed_resolution_rpm) return current;
    return r;
  };

  Segment current{log.phase[0], has_setpoint ? log.setpoint_rpm[0] : rounded(log.n_rpm[0]), 0, 0, 0};
  auto rep_of = [&](std::size_t row) { return has_rep ? log.rep[row] : 0; };
  int current_rep = rep_of(0);
  for (std::size_t i = 1; i <= n; ++i) {
    bool boundary = (i == n);
    double sp = current.setpoint_rpm;
    if (!boundary) {
      sp = setpoint_of(i, current.setpoint_rpm);
      boundary = log.phase[i] != current.phase || !same_setpoint(sp, current.setpoint_rpm, speed_resolution_rpm) ||
                 rep_of(i) != current_rep;
    }
    if (!boundary) continue;
    current.end_row = i;
    current.rep = current_rep;
    segments.push_back(current);
    if (i < n) {
      current = Segment{log.phase[i], sp, 0, i, 0};
      current_rep = rep_of(i);
    }
  }

  auto key_of = [&](double rpm) { return static_cast<long long>(std::llround(rpm / speed_resolution_rpm)); };
  // Legs, per phase, in file order: with `rep` within each repetition; without it the legs
  // decide the repetitions (a repetition ends when a leg would go a way it has already gone).
  for (const auto phase : {forcelog::Phase::work, forcelog::Phase::tare}) {
    std::vector<Segment*> seq;
    for (auto& s : segments)
      if (s.phase == phase) seq.push_back(&s);
    int inferred_rep = 1;
    bool went_up = false, went_down = false, went_single = false;
    std::set<long long> seen;  // setpoints of the current (inferred) repetition
    int leg_number = 0;
    const Segment* prev = nullptr;  // previous segment of this phase in this repetition
    for (std::size_t k = 0; k < seq.size();) {
      Segment& head = *seq[k];
      if (has_rep && prev && prev->rep != head.rep) prev = nullptr, leg_number = 0;
      // The leg: as long as the setpoints keep going one way.
      std::size_t end = k + 1;
      int dir = 0;
      while (end < seq.size() && (!has_rep || seq[end]->rep == head.rep)) {
        const double step = seq[end]->setpoint_rpm - seq[end - 1]->setpoint_rpm;
        if (same_setpoint(seq[end]->setpoint_rpm, seq[end - 1]->setpoint_rpm, speed_resolution_rpm)) break;
        const int d = step > 0 ? 1 : -1;
        if (dir != 0 && d != dir) break;
        dir = d;
        ++end;
      }
      if (dir == 0 && prev && !same_setpoint(head.setpoint_rpm, prev->setpoint_rpm, speed_resolution_rpm))
        dir = head.setpoint_rpm > prev->setpoint_rpm ? 1 : -1;  // one visit after a turn: the way it came
      const Leg leg = dir > 0 ? Leg::up : dir < 0 ? Leg::down : Leg::single;
      if (!has_rep) {
        // A single visit of a setpoint this repetition has already seen is a revisit too.
        const bool again = (leg == Leg::up && went_up) || (leg == Leg::down && went_down) ||
                           (leg == Leg::single && (went_single || seen.count(key_of(head.setpoint_rpm))));
        if (again) {
          ++inferred_rep;
          went_up = went_down = went_single = false;
          seen.clear();
          leg_number = 0;
        }
        (leg == Leg::up ? went_up : leg == Leg::down ? went_down : went_single) = true;
        for (std::size_t i = k; i < end; ++i) seen.insert(key_of(seq[i]->setpoint_rpm));
      }
      for (std::size_t i = k; i < end; ++i) {
        seq[i]->leg = leg;
        seq[i]->leg_number = leg_number;
        seq[i]->visit_in_leg = static_cast<int>(i - k);
        if (!has_rep) seq[i]->rep = inferred_rep;
      }
      ++leg_number;
      prev = seq[end - 1];
      k = end;
    }
  }
  if (!has_rep) {
    // Idle rows belong to no repetition; number them as the spec says, by visits.
    std::map<std::pair<int, long long>, int> visits;
    for (auto& s : segments) {
      if (s.phase != forcelog::Phase::idle) continue;
      const auto key = std::make_pair(static_cast<int>(s.phase),
                                      static_cast<long long>(std::llround(s.setpoint_rpm / speed_resolution_rpm)));
      s.rep = ++visits[key];
    }
  }
  return segments;
}

}  // namespace rheo::reduction
