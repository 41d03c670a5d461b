#include "reduction/segments.hpp"

#include <cmath>
#include <map>
#include <set>
#include <utility>

namespace rheo::reduction {

const char* to_string(Leg leg) {
  switch (leg) {
    case Leg::up:
      return "up";
    case Leg::down:
      return "down";
    case Leg::single:
      return "single";
  }
  return "?";
}

bool same_setpoint(double a_rpm, double b_rpm, double speed_resolution_rpm) {
  return std::abs(a_rpm - b_rpm) < 0.5 * speed_resolution_rpm;
}

SegmentSplitter::SegmentSplitter(double speed_resolution_rpm, bool has_setpoint, bool has_rep, bool speed_is_measured)
    : resolution_rpm_(speed_resolution_rpm),
      has_setpoint_(has_setpoint),
      has_rep_(has_rep),
      speed_is_measured_(speed_is_measured) {}

double SegmentSplitter::rounded(double rpm) const { return std::round(rpm / resolution_rpm_) * resolution_rpm_; }

bool SegmentSplitter::add(std::size_t row, forcelog::Phase phase, double n_rpm, double setpoint_rpm, int rep,
                          Segment& done) {
  const int rep_or_0 = has_rep_ ? rep : 0;
  if (!started_) {
    started_ = true;
    current_ = Segment{phase, has_setpoint_ ? setpoint_rpm : rounded(n_rpm), 0, row, 0};
    current_rep_ = rep_or_0;
    return false;
  }
  double sp = 0;
  if (has_setpoint_) {
    sp = setpoint_rpm;
  } else if (speed_is_measured_ && std::abs(n_rpm - current_.setpoint_rpm) <= resolution_rpm_) {
    sp = current_.setpoint_rpm;
  } else {
    sp = rounded(n_rpm);
  }
  if (phase == current_.phase && same_setpoint(sp, current_.setpoint_rpm, resolution_rpm_) && rep_or_0 == current_rep_)
    return false;
  current_.end_row = row;
  current_.rep = current_rep_;
  done = current_;
  current_ = Segment{phase, sp, 0, row, 0};
  current_rep_ = rep_or_0;
  return true;
}

bool SegmentSplitter::finish(std::size_t rows, Segment& done) {
  if (!started_) return false;
  started_ = false;
  current_.end_row = rows;
  current_.rep = current_rep_;
  done = current_;
  return true;
}

std::vector<Segment> split_segments(const forcelog::ForceLog& log, double speed_resolution_rpm) {
  std::vector<Segment> segments;
  const std::size_t n = log.rows();
  const bool has_setpoint = !log.setpoint_rpm.empty();
  const bool has_rep = !log.rep.empty();
  SegmentSplitter splitter(speed_resolution_rpm, has_setpoint, has_rep, log.speed_is_measured);
  Segment done;
  for (std::size_t i = 0; i < n; ++i) {
    if (splitter.add(i, log.phase[i], log.n_rpm[i], has_setpoint ? log.setpoint_rpm[i] : 0.0, has_rep ? log.rep[i] : 0,
                     done))
      segments.push_back(done);
  }
  if (splitter.finish(n, done)) segments.push_back(done);
  assign_legs(segments, speed_resolution_rpm, has_rep);
  return segments;
}

void assign_legs(std::vector<Segment>& segments, double speed_resolution_rpm, bool has_rep) {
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
}

}  // namespace rheo::reduction
