#pragma once
// The run's records as types, defined once: the kinds of event the engine writes into the store
// (and shows the observer), each with its payload, and the phases of the status the displays
// show. The stored text of a kind or a phase never changes (existing stores and the live page read
// it); to_string and the *_from_string functions are the only place it is spelled.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace rheo::run {

enum class EventKind {
  amplifier,  // the session opened: the amplifier's identity
  drive_enabled,
  drive_stopped,    // the normal stop at the end of the plan
  drive_inhibited,  // the exit path's inhibit, with the reason the run ended
  drive_fault,      // the drive tripped
  disk_space,       // little room left where the store is
  speed_set,
  speed_not_reached,  // the ramp timed out
  speed_estimate,     // the drive's estimate disagrees with the setpoint it reports reached
  prompt,
  prompt_done,
  note,
  pause,
  phase,  // a dwell entered its working or tare phase
  steady,
  not_steady,
  // What the amplifier's driver met and handled (daq::AmplifierIncident).
  amplifier_warning,
  amplifier_resync,
  amplifier_reread,
  amplifier_link_lost,
  amplifier_link_restored,
  amplifier_gap,
  amplifier_overrun,
};
inline constexpr EventKind last_event_kind = EventKind::amplifier_overrun;

std::string_view to_string(EventKind kind);
std::optional<EventKind> event_kind_from_string(std::string_view text);

// What the displays show as the engine's phase. Not the recorded row phase (forcelog::Phase:
// work, tare, idle): prompt and pause are idle rows, done comes after the last row.
// done: the plan completed; stopped: the run ended early (an error, the operator, a lost link),
// with the drive inhibited and the reason as the status message.
enum class StatusPhase { idle, work, tare, prompt, pause, done, stopped };
inline constexpr StatusPhase last_status_phase = StatusPhase::stopped;
std::string_view to_string(StatusPhase phase);
std::optional<StatusPhase> status_phase_from_string(std::string_view text);

// The payload of each kind, as stored (JSON objects; the field names are the keys).
namespace event {

struct Amplifier {
  static constexpr EventKind kind = EventKind::amplifier;
  std::string identity;
  double rate_hz = 0;
};
struct DriveEnabled {
  static constexpr EventKind kind = EventKind::drive_enabled;
  int address = 0;
};
struct DriveStopped {
  static constexpr EventKind kind = EventKind::drive_stopped;
  bool acknowledged = false;
  bool broadcast = false;
};
struct DriveInhibited {
  static constexpr EventKind kind = EventKind::drive_inhibited;
  bool acknowledged = false;
  bool broadcast = false;
  std::string problem;
  std::string reason;
};
struct DriveFault {
  static constexpr EventKind kind = EventKind::drive_fault;
  int fault = 0;
  std::string meaning;
};
struct DiskSpace {
  static constexpr EventKind kind = EventKind::disk_space;
  std::string message;
};
struct SpeedSet {
  static constexpr EventKind kind = EventKind::speed_set;
  double setpoint_rpm = 0;
  double frequency_hz = 0;
};
struct SpeedNotReached {
  static constexpr EventKind kind = EventKind::speed_not_reached;
  double setpoint_rpm = 0;
  double cell_rpm = 0;
};
struct SpeedEstimate {
  static constexpr EventKind kind = EventKind::speed_estimate;
  double setpoint_rpm = 0;
  double estimate_rpm = 0;
  double error_pct = 0;
};
struct Prompt {
  static constexpr EventKind kind = EventKind::prompt;
  std::string message;
  int rep = 0;
};
struct PromptDone {
  static constexpr EventKind kind = EventKind::prompt_done;
  std::string message;
  double bed_height_mm = 0;
  bool plate_lifted = false;
};
struct Note {
  static constexpr EventKind kind = EventKind::note;
  std::string message;
};
struct Pause {
  static constexpr EventKind kind = EventKind::pause;
  double seconds = 0;
};
struct Phase {
  static constexpr EventKind kind = EventKind::phase;
  std::string phase;  // "work" or "tare"
  double setpoint_rpm = 0;
  int rep = 0;
};
struct Steady {
  static constexpr EventKind kind = EventKind::steady;
  double setpoint_rpm = 0;
  double after_s = 0;
};
struct NotSteady {
  static constexpr EventKind kind = EventKind::not_steady;
  double setpoint_rpm = 0;
  double after_s = 0;
};
// Every amplifier_* kind.
struct AmplifierIncident {
  std::string message;
  std::uint64_t at_sample = 0;
  std::uint64_t lost_samples = 0;
};

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Amplifier, identity, rate_hz)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(DriveEnabled, address)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(DriveStopped, acknowledged, broadcast)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(DriveInhibited, acknowledged, broadcast, problem, reason)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(DriveFault, fault, meaning)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(DiskSpace, message)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SpeedSet, setpoint_rpm, frequency_hz)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SpeedNotReached, setpoint_rpm, cell_rpm)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SpeedEstimate, setpoint_rpm, estimate_rpm, error_pct)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Prompt, message, rep)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(PromptDone, message, bed_height_mm, plate_lifted)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Note, message)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Pause, seconds)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Phase, phase, setpoint_rpm, rep)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Steady, setpoint_rpm, after_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(NotSteady, setpoint_rpm, after_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(AmplifierIncident, message, at_sample, lost_samples)

}  // namespace event
}  // namespace rheo::run
