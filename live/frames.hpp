#pragma once
// What the run engine shows while it records: copies of calibrated samples, the plan's status,
// the reduced points as each speed completes, and events. Display-only; the store keeps the truth.
#include <cstddef>
#include <optional>
#include <string>

namespace rheo::live {

// One calibrated sample on the amplifier's time base (seconds since the run started).
struct SampleFrame {
  double t_s = 0;
  double Fn_N = 0;
  double Ft_N = 0;
  double delta_mm = 0;
  double n_rpm = 0;
};

struct StatusFrame {
  std::string phase;  // run::StatusPhase as text: "idle", "work", "tare", "prompt", "pause", "done",
                      // "stopped"
  double setpoint_rpm = 0;
  int rep = 0;  // 1-based repetition being run; 0 before the first
  int reps_total = 0;
  std::size_t step = 0;  // plan steps completed
  std::size_t steps_total = 0;
  std::optional<double> time_to_steady_s;  // estimate; none when unknown
  std::string message;                     // operator prompt or last event
};

// A reduced point (paper Eqs. 1-4) for one speed of one repetition.
struct PointFrame {
  double setpoint_rpm = 0;
  int rep = 0;
  double gamma_dot_per_s = 0;
  double tau_Pa = 0;
  double sigma_Pa = 0;
  double ratio = 0;  // tau / sigma_n
};

struct EventFrame {
  std::string kind;  // "speed set", "steady", "fault", ...
  std::string message;
};

}  // namespace rheo::live
