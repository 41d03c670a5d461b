#pragma once
// The run engine's observer that feeds the live view: samples, the plan's status, readable
// events, and a reduced point (the paper's Eqs. 1-4) as each speed completes. A working speed is
// complete when its tare at the same setpoint has been recorded (the paper's protocol runs all
// working speeds of a repetition, then lifts the plate and runs them again for the seal friction),
// so in a repetition the points appear during its tare speeds; a plan without a tare gets its
// points uncorrected, as its reduction does. These points are for watching: the report's points
// come from the full reduction of the stored run (steady-state windows, tare matching,
// statistics over repetitions).
#include <map>
#include <utility>

#include "live/live_feed.hpp"
#include "profile/rig_profile.hpp"
#include "run/engine.hpp"

namespace rheo::live {

class RunFeed final : public run::RunObserver {
 public:
  // `with_tare`: the plan records a tare (run::Plan::tare != none). `rig` and `feed` outlive this.
  RunFeed(LiveFeed& feed, const profile::RigProfile& rig, bool with_tare);

  void on_status(const run::EngineStatus& status) override;
  void on_samples(const std::vector<run::LiveSample>& samples) override;
  void on_event(run::EventKind kind, const std::string& payload_json) override;
  void on_segment(const std::string& phase, double setpoint_rpm, int rep, double Fn_N, double Ft_N, double delta_mm,
                  double n_rpm) override;

  std::size_t points_published() const { return points_published_; }

 private:
  struct Work {
    double Fn_N, Ft_N, delta_mm, n_rpm;
  };
  void publish_point(double setpoint_rpm, int rep, const Work& work, double tare_Fn_N, double tare_Ft_N);

  LiveFeed& feed_;
  const profile::RigProfile& rig_;
  const bool with_tare_;
  std::map<std::pair<int, double>, Work> waiting_for_tare_;  // (rep, setpoint) -> work readings
  std::vector<SampleFrame> frames_;
  std::size_t points_published_ = 0;
};

// The line a display shows for an engine event: its message, or its payload in words. Empty for
// the events a status line already shows (speed set, phase entered).
std::string describe_event(run::EventKind kind, const std::string& payload_json);
// The same for a stored event, whose kind is text (an unknown kind: its message or its payload).
std::string describe_engine_event(const std::string& kind, const std::string& payload_json);

}  // namespace rheo::live
