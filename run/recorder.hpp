#pragma once
// The run's streams in the store, in the column order of rheo-forcelog/1 so that `rheo export`
// turns a live run into a force log; the raw counts are kept beside them. One block of rows is
// one transaction: a kill after append() returns loses nothing of it. The engine decides what
// the rows hold; the recorder only knows how they are stored.
#include <cstdint>
#include <string>
#include <vector>

#include "forcelog/force_log.hpp"
#include "profile/rig_profile.hpp"
#include "run/events.hpp"
#include "store/store.hpp"

namespace rheo::run {

struct RecordedRows {
  std::vector<double> t, Fn, Ft, delta, n, setpoint, drive_hz, n_est;
  std::vector<forcelog::Phase> phase;
  std::vector<std::int32_t> rep, Fn_raw, Ft_raw, delta_raw;

  std::size_t size() const { return t.size(); }
};

class Recorder {
 public:
  // Adds the run's 13 streams (names, units and calibrations from the rig profile).
  Recorder(store::Store& store, store::RunId run, const profile::RigProfile& rig);

  // One block of rows, committed before the call returns.
  void append(const RecordedRows& rows);
  // An event at stored row `row` (the engine's row of the sample at which it happened: one of a
  // block already stored, or one yet to come when the reader is behind the device); the payload is
  // the JSON of its event::* type (run/events.hpp).
  void event(EventKind kind, const std::string& payload_json, std::int64_t row);
  std::int64_t rows() const { return rows_; }

 private:
  store::StreamId add(const char* name, const char* unit, store::SampleType type, double rate, std::string calibration);

  store::Store& store_;
  store::RunId run_;
  std::int64_t rows_ = 0;
  store::StreamId t_, Fn_, Ft_, delta_, n_, phase_, setpoint_, rep_, Fn_raw_, Ft_raw_, delta_raw_, drive_hz_, n_est_;
  std::vector<std::string> phase_text_;  // reused between blocks
};

}  // namespace rheo::run
