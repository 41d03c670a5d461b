#pragma once
// What held from which sample on: the engine writes down, at the amplifier's sample index at which
// it happened, each change of what it commanded (setpoint, phase, repetition) and each drive
// reading, and files every row under the entry in force at the row's own sample index. A reader
// that falls behind the device (a loaded host, a slow commit) then still labels an old row with
// the state it was measured in, not with the state at the time it was read.
#include <cstdint>
#include <deque>

namespace rheo::run {

template <class State>
class SampleSchedule {
 public:
  explicit SampleSchedule(State initial) { entries_.push_back({0, initial}); }

  // `state` holds from sample `from` on. Entries are kept in order: a change dated before the
  // latest one (an estimate of "now" that went back a little) is dated at the latest one instead.
  void set(std::uint64_t from, const State& state) {
    if (from <= entries_.back().from) {
      const std::uint64_t at = entries_.back().from;
      if (entries_.size() > 1)
        entries_.pop_back();  // the first entry stays, so that every row has one
      else
        entries_.clear();
      from = at;
    }
    entries_.push_back({from, state});
  }

  // The state of sample `index`: the latest entry from at or before it.
  const State& at(std::uint64_t index) const {
    for (auto it = entries_.rbegin(); it != entries_.rend(); ++it)
      if (it->from <= index) return it->state;
    return entries_.front().state;
  }

  const State& latest() const { return entries_.back().state; }
  std::uint64_t latest_from() const { return entries_.back().from; }

  // Drops the entries no sample at or after `index` can need (keeps the one in force there).
  void forget_before(std::uint64_t index) {
    while (entries_.size() > 1 && entries_[1].from <= index) entries_.pop_front();
  }

  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    std::uint64_t from;
    State state;
  };
  std::deque<Entry> entries_;
};

}  // namespace rheo::run
