#pragma once
// The run engine: executes a test plan on a rig — sets each speed, waits for steady state live,
// records, asks the operator for the manual steps, runs the tare, repeats — with the amplifier's
// sample clock as the time base, and writes the run into the store as it goes (every block
// committed, an event for every step). One thread: the drivers are synchronous with bounded
// timeouts, and each amplifier block is followed by a drive poll, which also keeps the drive's
// communication watchdog fed. The engine knows the devices only through daq::Amplifier and
// daq::Drive (daq/amplifier.hpp, daq/drive.hpp); execute_plan on two transports puts the SPIDER8
// and Lenze drivers behind them.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "daq/amplifier.hpp"
#include "daq/drive.hpp"
#include "daq/transport/transport.hpp"
#include "profile/rig_profile.hpp"
#include "run/events.hpp"
#include "run/plan.hpp"
#include "store/store.hpp"

namespace rheo::run {

// What the engine knows at any moment, for displays.
struct EngineStatus {
  StatusPhase phase = StatusPhase::idle;
  double setpoint_rpm = 0;
  int rep = 0;
  int reps_total = 0;
  std::size_t step = 0;
  std::size_t steps_total = 0;
  double t_s = 0;                          // amplifier time
  std::optional<double> time_to_steady_s;  // rough estimate while waiting
  std::string message;
};

struct LiveSample {
  double t_s, Fn_N, Ft_N, delta_mm, n_rpm;
};

// Displays and reports hang here; every call comes from the engine thread and must be quick.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_status(const EngineStatus&) {}
  virtual void on_samples(const std::vector<LiveSample>&) {}
  // Every event as it is stored: its kind and its payload (the JSON of run/events.hpp's event::*).
  virtual void on_event(EventKind /*kind*/, const std::string& /*payload_json*/) {}
  // A segment finished steady: its mean readings (the reduced point comes after the run).
  virtual void on_segment(const std::string& /*phase*/, double /*setpoint_rpm*/, int /*rep*/, double /*Fn_N*/,
                          double /*Ft_N*/, double /*delta_mm*/, double /*n_rpm*/) {}
};

// The operator's manual steps. The engine keeps acquiring while a prompt is open and asks after
// every block whether it is done, so the amplifier is never left unread.
class Operator {
 public:
  virtual ~Operator() = default;
  // `elapsed_s` is amplifier time since the prompt opened; `bed_height_mm` the live δ.
  virtual bool prompt_done(const Step& step, double elapsed_s, double bed_height_mm) = 0;
};

struct RunOutcome {
  store::RunId run = 0;
  store::ExitStatus status = store::ExitStatus::success;
  std::string reason;
  std::uint64_t rows = 0;
  std::uint64_t gaps = 0;
};

struct EngineOptions {
  std::optional<std::int64_t> seed;  // of a simulated rig, recorded in the start record
  std::string metadata_json = "{}";  // anything else for the start record
  // Cell speed counts as reached when the drive's estimate is within this fraction of it.
  double speed_tolerance = 0.02;
  // Device seconds per wall second of a simulated rig (its time scale); 1 on the real rig. The
  // amplifier's driver estimates the samples lost in a gap from the time that passed. Used where
  // execute_plan builds the SPIDER8 driver from the profile (the transport overload).
  double device_clock_scale = 1;
  // Called after every block; return true to stop the run (Ctrl-C, a closed window).
  std::function<bool()> stop_requested;
};

// A full disk stops a run cleanly (store::StoreFullError), but better to say so before it starts:
// the plan's longest possible recording (every dwell to its max_dwell_s, the ramp timeout, then
// record_s) at about 110 bytes a row (13 streams; measured on the bundled plan: 14.2 MB for
// 129 898 rows), doubled for the WAL and index growth, against `available_bytes` where the store
// is. The engine puts it in the run as a "disk_space" event.
std::optional<std::string> disk_space_warning(const Plan& plan, const profile::RigProfile& rig,
                                              const std::string& where, std::uintmax_t available_bytes);

// Runs the plan; every way out ends with the drive inhibited and a stop record. Throws only for
// problems before the run starts (a plan that does not fit the rig); everything after is in the
// outcome and the store.
RunOutcome execute_plan(const Plan& plan, const profile::RigProfile& rig, daq::Amplifier& amplifier, daq::Drive& drive,
                        store::Store& store, Operator& op, RunObserver* observer = nullptr,
                        const EngineOptions& options = {});

// The same on the rig's own devices: a SPIDER8 on `amplifier_link` and a Lenze 8200 on
// `drive_link`, their drivers set up from the profile (refused here, before a run is opened).
RunOutcome execute_plan(const Plan& plan, const profile::RigProfile& rig, daq::Transport& amplifier_link,
                        daq::Transport& drive_link, store::Store& store, Operator& op, RunObserver* observer = nullptr,
                        const EngineOptions& options = {});

}  // namespace rheo::run
