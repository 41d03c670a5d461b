#include "run/engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "daq/lenze/drive.hpp"
#include "daq/spider8/amplifier.hpp"
#include "forcelog/columns.hpp"
#include "reduction/steady_state.hpp"
#include "run/events.hpp"
#include "run/recorder.hpp"
#include "run/sample_schedule.hpp"

namespace rheo::run {
namespace {

using nlohmann::json;

// Ends the run early, with a status and a reason for the stop record.
struct RunStopped : std::runtime_error {
  RunStopped(store::ExitStatus s, const std::string& why) : std::runtime_error(why), status(s) {}
  store::ExitStatus status;
};

using forcelog::Phase;

// The plan's "work" / "tare" as the phase recorded with each row.
Phase recorded_phase(const std::string& step_phase) {
  const auto phase = forcelog::phase_from_string(step_phase);
  if (!phase) throw std::invalid_argument("a dwell's phase must be work or tare, not '" + step_phase + "'");
  return *phase;
}

// The live run calls a phase steady by the profile's criterion tightened by this share, so that the
// reduction, judging the stored rows later by the profile's own criterion, agrees: a window the
// live check passed at the limit (a slow tare transient drifting 0.049 N against 0.050 N) was
// otherwise refused offline one sample short of a full window.
constexpr double live_steady_margin = 0.8;

profile::SteadyState live_steady_criterion(profile::SteadyState s) {
  s.max_drift_N *= live_steady_margin;
  s.max_drift_rel *= live_steady_margin;
  s.drift_z *= live_steady_margin;
  s.max_sd_N *= live_steady_margin;
  s.max_sd_rel *= live_steady_margin;
  return s;
}

// The readings of a dwell's working (or tare) phase: what the steady check looks at and what the
// display's point is the mean of.
struct SegmentReadings {
  std::vector<double> t, Fn, Ft, delta, n;

  void clear() { t.clear(), Fn.clear(), Ft.clear(), delta.clear(), n.clear(); }
  void add(double t_s, double Fn_N, double Ft_N, double delta_mm, double n_rpm) {
    t.push_back(t_s), Fn.push_back(Fn_N), Ft.push_back(Ft_N), delta.push_back(delta_mm), n.push_back(n_rpm);
  }
  // Mean of `v` over the rows at or after `from_s`; the last value when there are none.
  double mean_since(const std::vector<double>& v, double from_s) const {
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (t[i] >= from_s) sum += v[i], ++count;
    return count ? sum / static_cast<double>(count) : v.back();
  }
};

EventKind incident_event_kind(daq::AmplifierIncident::Kind kind) {
  using In = daq::AmplifierIncident::Kind;
  switch (kind) {
    case In::warning:
      return EventKind::amplifier_warning;
    case In::resync:
      return EventKind::amplifier_resync;
    case In::reread:
      return EventKind::amplifier_reread;
    case In::link_lost:
      return EventKind::amplifier_link_lost;
    case In::link_restored:
      return EventKind::amplifier_link_restored;
    case In::gap:
      return EventKind::amplifier_gap;
    case In::overrun:
      return EventKind::amplifier_overrun;
  }
  return EventKind::amplifier_warning;
}

class Engine {
 public:
  Engine(const Plan& plan, const profile::RigProfile& rig, daq::Amplifier& amp, daq::Drive& drive, store::Store& store,
         Operator& op, RunObserver* observer, const EngineOptions& options, store::RunId run)
      : plan_(plan),
        rig_(rig),
        op_(op),
        observer_(observer),
        options_(options),
        recorder_(store, run, rig),
        amp_(amp),
        drive_(drive),
        rate_hz_(rig.amplifier.sample_rate_hz) {
    amp_.while_waiting([this] { keep_drive_alive(); });
  }
  ~Engine() { amp_.while_waiting({}); }
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  void run() {
    const auto identity = amp_.start_session();
    amp_.configure();
    event(event::Amplifier{identity, rig_.amplifier.sample_rate_hz});
    drive_.enable();
    event(event::DriveEnabled{rig_.drive.address});
    amp_.start();
    const auto steps = expand_plan(plan_);
    status_.steps_total = steps.size();
    status_.reps_total = plan_.repetitions;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      status_.step = i + 1;
      const Step& step = steps[i];
      status_.rep = step.rep;
      if (step.rep != commanded_.latest().rep) {
        Commanded next = commanded_.latest();
        next.rep = step.rep;
        commanded_.set(sample_now(), next);
      }
      switch (step.kind) {
        case StepKind::prompt:
          run_prompt(step);
          break;
        case StepKind::dwell:
          run_dwell(step);
          break;
        case StepKind::pause:
          run_pause(step);
          break;
      }
    }
    set_speed(0);
    // Whatever the device measured up to the last setpoint is read and stored before the drive
    // stops: a reader that fell behind leaves no backlog unrecorded.
    const std::uint64_t last_sample = sample_now();
    status_.phase = StatusPhase::done;
    while (next_sample_ < last_sample) {
      acquire();
      publish_status("plan complete; storing the amplifier's backlog");
    }
    publish_status("plan complete");
    const auto outcome = drive_.stop();
    event(event::DriveStopped{outcome.acknowledged, outcome.broadcast_sent});
    amp_.stop();
  }

  // The amplifier's driver calls back while it waits on the device (a reply, a reconnect that
  // takes seconds), and the engine calls it around each block's commit (SQLite on a loaded disk);
  // the drive hears from us at least every few hundred ms meanwhile, so that its communication
  // watchdog (about 1 s) does not trip the motor while the amplifier link is down.
  void keep_drive_alive(std::chrono::milliseconds quiet_for = std::chrono::milliseconds(300)) noexcept {
    if (std::chrono::steady_clock::now() - last_drive_contact_ < quiet_for) return;
    try {
      drive_.keep_alive();
      last_drive_contact_ = std::chrono::steady_clock::now();
    } catch (const std::exception&) {
      // The regular poll after the block reports a drive that does not answer.
    }
  }

  // The exit path: inhibit first (safety before data), then say what happened.
  daq::DriveStopOutcome inhibit_now() noexcept { return drive_.inhibit_now(); }
  // The last status of a run that ended early: the display shows it stopped, and why.
  void publish_stopped(const std::string& reason) {
    status_.phase = StatusPhase::stopped;
    publish_status(reason);
  }
  std::int64_t rows() const { return recorder_.rows(); }
  std::uint64_t gaps() const { return gaps_; }
  // An event now: at the device's sample index as far as the host can tell (sample_now()).
  template <class Payload>
  void event(const Payload& payload) {
    event_at(sample_now(), payload);
  }
  // An event at amplifier sample `sample` (one the engine has read, or one it has yet to read).
  template <class Payload>
  void event_at(std::uint64_t sample, const Payload& payload) {
    emit(Payload::kind, payload, sample);
  }
  template <class Payload>
  void emit(EventKind kind, const Payload& payload, std::uint64_t sample) {
    const std::string text = json(payload).dump();
    recorder_.event(kind, text, row_of(sample));
    if (observer_) observer_->on_event(kind, text);
  }

 private:
  // What the engine commanded, filed with every row from the sample at which it was commanded.
  struct Commanded {
    Phase phase = Phase::idle;
    double setpoint_rpm = 0;
    int rep = 0;
  };
  // The drive's latest poll, filed with every row from the sample at which it was polled.
  struct DriveReading {
    double cell_rpm = 0, output_frequency_hz = 0;
  };

  // The device's sample clock now, as far as the host can tell: its count when last asked plus the
  // time since on its clock (device seconds per host second: options_.device_clock_scale), never
  // before the next sample to be read. The count is taken before the query was sent, so the
  // estimate errs late by the query's latency, never early: a change is never dated before it
  // happened.
  std::uint64_t sample_now() const {
    std::uint64_t now = std::max(next_sample_, device_sample_);
    if (device_counted_at_) {
      const double since_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - *device_counted_at_).count();
      const double more = std::ceil(std::max(0.0, since_s) * options_.device_clock_scale * rate_hz_);
      now = std::max(now, device_sample_ + static_cast<std::uint64_t>(more));
    }
    return now;
  }
  double sample_now_s() const { return static_cast<double>(sample_now()) / rate_hz_; }

  // The stored row of amplifier sample `sample` (rows count the samples read; a gap's lost samples
  // have none): for a sample not read yet, the row it will get if nothing is lost before it.
  std::int64_t row_of(std::uint64_t sample) const {
    const auto offset = static_cast<std::int64_t>(sample) - static_cast<std::int64_t>(next_sample_);
    return std::max<std::int64_t>(0, recorder_.rows() + offset);
  }

  static std::uint64_t samples_in(double seconds, double rate_hz) {
    return static_cast<std::uint64_t>(std::ceil(std::max(0.0, seconds) * rate_hz - 1e-9));
  }

  // Reads one amplifier block, records it, polls the drive; returns the time of its last row
  // (amplifier time). Each row is filed under what held at its own sample index.
  double acquire() {
    if (options_.stop_requested && options_.stop_requested())
      throw RunStopped(store::ExitStatus::aborted, "stopped by the operator");
    if (const auto why = drive_.stop_requested()) throw RunStopped(store::ExitStatus::aborted, *why);
    const daq::AmplifierBlock block = amp_.read();
    bool link_lost = false;
    for (const auto& e : block.incidents) {
      using Kind = daq::AmplifierIncident::Kind;
      if (e.kind == Kind::gap || e.kind == Kind::overrun) ++gaps_;
      link_lost = link_lost || e.kind == Kind::link_lost;
      emit(incident_event_kind(e.kind), event::AmplifierIncident{e.message, e.at_sample, e.lost_samples}, next_sample_);
    }
    if (link_lost && plan_.stop_on_amplifier_link_loss)
      throw RunStopped(
          store::ExitStatus::failed,
          "the amplifier link was lost and restored (events amplifier_link_lost, amplifier_gap); the plan says "
          "[faults] amplifier_link_lost = \"stop\"");
    if (pos_Fn_ == npos) {
      pos_Fn_ = block.position_of(rig_.normal_force.amplifier_channel);
      pos_Ft_ = block.position_of(rig_.tangential_force.amplifier_channel);
      pos_delta_ = block.position_of(rig_.bed_height.amplifier_channel);
    }
    RecordedRows rows;
    std::vector<LiveSample> live;
    for (std::size_t r = 0; r < block.rows; ++r) {
      const std::uint64_t sample = block.first_sample + r;
      const double t = block.time_s(r);
      Commanded commanded = commanded_.at(sample);
      // Past the end of the hold in progress (known before its rows are read): no longer its rows.
      if (commanded.phase != Phase::idle && hold_last_sample_ && sample > *hold_last_sample_)
        commanded.phase = Phase::idle;
      const DriveReading& drive = drive_readings_.at(sample);
      const double Fn = block.physical[block.at(r, pos_Fn_)], Ft = block.physical[block.at(r, pos_Ft_)];
      const double delta = block.physical[block.at(r, pos_delta_)];
      rows.t.push_back(t);
      rows.Fn.push_back(Fn);
      rows.Ft.push_back(Ft);
      rows.delta.push_back(delta);
      // A drive without an encoder knows its speed only through the slip arithmetic; while it
      // holds a setpoint the setpoint is the record (rheo-forcelog/1 speed_source: setpoint) and
      // the estimate goes beside it.
      const bool holding = commanded.phase != Phase::idle;
      rows.n.push_back(holding ? commanded.setpoint_rpm : drive.cell_rpm);
      rows.n_est.push_back(drive.cell_rpm);
      rows.phase.push_back(commanded.phase);
      rows.setpoint.push_back(commanded.setpoint_rpm);
      rows.rep.push_back(commanded.rep);
      rows.Fn_raw.push_back(block.raw[block.at(r, pos_Fn_)]);
      rows.Ft_raw.push_back(block.raw[block.at(r, pos_Ft_)]);
      rows.delta_raw.push_back(block.raw[block.at(r, pos_delta_)]);
      rows.drive_hz.push_back(drive.output_frequency_hz);
      live.push_back({t, Fn, Ft, delta, rows.n.back()});
      if (holding) {
        segment_.add(t, Fn, Ft, delta, commanded.setpoint_rpm);
        segment_last_sample_ = sample;
      }
      last_delta_mm_ = delta;
    }
    // The commit may wait on the disk (fsync under load): the drive hears from us just before it,
    // so that the commit has nearly the whole watchdog time (about 1 s) to itself.
    keep_drive_alive(std::chrono::milliseconds(100));
    recorder_.append(rows);
    if (block.rows > 0) {
      now_s_ = block.time_s(block.rows - 1);
      next_sample_ = block.first_sample + block.rows;
    }
    device_sample_ = std::max(device_sample_, next_sample_ + block.backlog_rows);
    device_counted_at_ = block.counted_at;
    commanded_.forget_before(next_sample_);
    drive_readings_.forget_before(next_sample_);
    if (observer_ && !live.empty()) observer_->on_samples(live);
    poll_drive();
    status_.t_s = now_s_;
    return now_s_;
  }

  void poll_drive() {
    last_drive_contact_ = std::chrono::steady_clock::now();
    const daq::DrivePoll reading = drive_.poll();
    cell_rpm_ = reading.cell_rpm;
    at_setpoint_ = reading.at_setpoint;
    drive_readings_.set(sample_now(), {reading.cell_rpm, reading.output_frequency_hz});
    if (reading.fault) {
      event(event::DriveFault{reading.fault->code, reading.fault->meaning});
      throw RunStopped(store::ExitStatus::failed,
                       "the drive tripped: " + reading.fault->meaning +
                           ". Check the drive and the cell; reset the trip on the drive (the "
                           "program never resets it itself)");
    }
  }

  // A new setpoint, filed from the sample at which the drive took it; the rows until then keep
  // the previous one.
  void set_speed(double rpm) {
    drive_.set_cell_speed_rpm(rpm);
    const std::uint64_t at = sample_now();
    commanded_.set(at, {Phase::idle, rpm, commanded_.latest().rep});
    event_at(at, event::SpeedSet{rpm, drive_.frequency_for_cell_rpm(rpm)});
  }

  void run_prompt(const Step& step) {
    status_.phase = StatusPhase::prompt;
    status_.time_to_steady_s.reset();
    set_speed(0);
    event(event::Prompt{step.message, step.rep});
    publish_status(step.message);
    // Amplifier time since the prompt opened: rows from before it (a backlog) count as none.
    const double opened = sample_now_s();
    for (;;) {
      const double t = acquire();
      if (op_.prompt_done(step, std::max(0.0, t - opened), last_delta_mm_)) break;
      publish_status(step.show_bed_height ? fmt::format("{} — δ = {:.2f} mm", step.message, last_delta_mm_)
                                          : step.message);
    }
    event(event::PromptDone{step.message, last_delta_mm_, step.plate_lifted});
    if (step.show_bed_height && std::abs(last_delta_mm_ - plan_.bed_height_mm) > plan_.bed_tolerance_mm)
      event(event::Note{fmt::format("bed height {:.3f} mm is outside {:.2f} ± {:.2f} mm", last_delta_mm_,
                                    plan_.bed_height_mm, plan_.bed_tolerance_mm)});
  }

  void run_pause(const Step& step) {
    status_.phase = StatusPhase::pause;
    const double start = sample_now_s();
    event(event::Pause{step.duration_s});
    while (acquire() - start < step.duration_s) publish_status(step.message);
  }

  // A dwell, in three steps: ramp to the setpoint; hold it until the forces are steady (or the
  // longest dwell has passed) and record for the plan's record time; hand the means of what was
  // recorded to the observer.
  void run_dwell(const Step& step) {
    ramp_to(step);
    const std::optional<double> steady_at = hold_and_record(step);
    publish_segment(step, steady_at);
  }

  // Idle rows until the drive reports the setpoint (its ramp generator's status bit) or its speed
  // estimate agrees; both are read after the new setpoint was written. The timeout counts on the
  // device's clock now, not on the (possibly old) rows read meanwhile.
  void ramp_to(const Step& step) {
    status_.phase = StatusPhase::idle;
    status_.setpoint_rpm = step.setpoint_rpm;
    status_.time_to_steady_s.reset();  // unknown until the speed is reached
    set_speed(step.setpoint_rpm);
    publish_status(fmt::format("ramping to {:g} rpm", step.setpoint_rpm));
    const double ramp_start = sample_now_s();
    const auto off_speed = [&] {
      return std::abs(cell_rpm_ - step.setpoint_rpm) > options_.speed_tolerance * step.setpoint_rpm;
    };
    acquire();
    while (!at_setpoint_ && off_speed()) {
      acquire();
      if (sample_now_s() - ramp_start > plan_.ramp_timeout_s) {
        event(event::SpeedNotReached{step.setpoint_rpm, cell_rpm_});
        throw RunStopped(store::ExitStatus::failed,
                         fmt::format("the cell did not reach {:g} rpm within {:g} s (drive reports {:.1f} rpm)",
                                     step.setpoint_rpm, plan_.ramp_timeout_s, cell_rpm_));
      }
    }
    if (off_speed())
      event(event::SpeedEstimate{step.setpoint_rpm, cell_rpm_,
                                 100.0 * (cell_rpm_ - step.setpoint_rpm) / step.setpoint_rpm});
  }

  // The working (or tare) phase: its rows are those from the sample at which the drive was seen
  // at the setpoint; it lasts until steady plus the record time, or until the longest dwell without
  // becoming steady, all counted in sample time on the rows of the phase themselves. A backlog of
  // older rows read first is filed as what it was (the ramp) and judged by nothing. Returns when it
  // became steady (amplifier time).
  std::optional<double> hold_and_record(const Step& step) {
    const Phase phase = recorded_phase(step.phase);
    status_.phase = phase == Phase::tare ? StatusPhase::tare : StatusPhase::work;
    segment_.clear();
    const std::uint64_t first_sample = sample_now();
    commanded_.set(first_sample, {phase, step.setpoint_rpm, step.rep});
    event_at(first_sample, event::Phase{step.phase, step.setpoint_rpm, step.rep});
    const double start = static_cast<double>(first_sample) / rate_hz_;
    const double min_dwell = effective_min_dwell_s(plan_, rig_), max_dwell = effective_max_dwell_s(plan_, rig_);
    const double record = phase == Phase::tare ? plan_.tare_record_s : plan_.record_s;
    hold_last_sample_ = first_sample + samples_in(max_dwell, rate_hz_);
    // The phase's rows end at its last sample; the rows after it (still at the setpoint, until
    // the next command) are idle.
    const auto end_hold = [&] {
      commanded_.set(*hold_last_sample_ + 1, {Phase::idle, step.setpoint_rpm, step.rep});
      hold_last_sample_.reset();
    };
    std::optional<double> steady_at;
    for (;;) {
      acquire();
      if (segment_.t.empty()) {
        publish_status("reading the amplifier's backlog");
        continue;
      }
      const double t = segment_.t.back();
      const double elapsed = t - start;
      if (!steady_at && elapsed >= min_dwell &&
          !reduction::trailing_window_unsteady(segment_.t, {segment_.Fn, segment_.Ft}, {"Fn_N", "Ft_N"},
                                               live_steady_)) {
        steady_at = t;
        hold_last_sample_ = segment_last_sample_ + samples_in(record, rate_hz_);
        event_at(segment_last_sample_, event::Steady{step.setpoint_rpm, elapsed});
      }
      status_.time_to_steady_s =
          steady_at ? std::optional<double>(0.0) : std::optional<double>(std::max(0.0, min_dwell - elapsed));
      publish_status(steady_at
                         ? fmt::format("steady; recording {:.0f} s more", std::max(0.0, record - (t - *steady_at)))
                         : fmt::format("waiting for steady state ({:.0f} s)", elapsed));
      if (segment_last_sample_ < *hold_last_sample_) continue;
      if (steady_at) {
        end_hold();
        return steady_at;
      }
      event_at(segment_last_sample_, event::NotSteady{step.setpoint_rpm, elapsed});
      end_hold();
      if (plan_.stop_if_unsteady)
        throw RunStopped(store::ExitStatus::failed, fmt::format("{} at {:g} rpm not steady after {:g} s", step.phase,
                                                                step.setpoint_rpm, max_dwell));
      return std::nullopt;
    }
  }

  // The recorded steady part (or, never steady, the trailing window): what the display's point
  // stands on. The report's points come from the reduction of the stored run.
  void publish_segment(const Step& step, std::optional<double> steady_at) {
    if (!observer_ || segment_.t.empty()) return;
    const double from = steady_at ? *steady_at : segment_.t.back() - rig_.steady_state.window_s;
    observer_->on_segment(step.phase, step.setpoint_rpm, step.rep, segment_.mean_since(segment_.Fn, from),
                          segment_.mean_since(segment_.Ft, from), segment_.mean_since(segment_.delta, from),
                          segment_.mean_since(segment_.n, from));
  }

  void publish_status(const std::string& message) {
    status_.message = message;
    if (observer_) observer_->on_status(status_);
  }

  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  const Plan& plan_;
  const profile::RigProfile& rig_;
  const profile::SteadyState live_steady_ = live_steady_criterion(rig_.steady_state);
  Operator& op_;
  RunObserver* observer_;
  const EngineOptions& options_;
  Recorder recorder_;
  daq::Amplifier& amp_;
  daq::Drive& drive_;
  const double rate_hz_;
  std::size_t pos_Fn_ = npos, pos_Ft_ = npos, pos_delta_ = npos;
  SampleSchedule<Commanded> commanded_{Commanded{}};
  SampleSchedule<DriveReading> drive_readings_{DriveReading{}};
  std::uint64_t next_sample_ = 0;    // the first sample not read yet
  std::uint64_t device_sample_ = 0;  // the device's sample count when it was last asked
  std::optional<std::chrono::steady_clock::time_point> device_counted_at_;
  std::optional<std::uint64_t> hold_last_sample_;  // the last sample of the hold in progress
  std::uint64_t segment_last_sample_ = 0;
  double cell_rpm_ = 0, now_s_ = 0, last_delta_mm_ = 0;  // the drive's latest poll; the last row read
  bool at_setpoint_ = false;
  std::chrono::steady_clock::time_point last_drive_contact_{};
  SegmentReadings segment_;
  EngineStatus status_;
  std::uint64_t gaps_ = 0;
};

}  // namespace

std::optional<std::string> disk_space_warning(const Plan& plan, const profile::RigProfile& rig,
                                              const std::string& where, std::uintmax_t available_bytes) {
  std::size_t dwells = 0;
  for (const auto& step : expand_plan(plan)) dwells += step.kind == StepKind::dwell;
  const double seconds = static_cast<double>(dwells) * (effective_max_dwell_s(plan, rig) + plan.ramp_timeout_s +
                                                        std::max(plan.record_s, plan.tare_record_s));
  const double bytes_needed = 2 * 110.0 * seconds * rig.amplifier.sample_rate_hz;
  if (static_cast<double>(available_bytes) >= bytes_needed) return std::nullopt;
  return fmt::format(
      "only {:.1f} MB free where the store is ({}); the plan may record up to {:.1f} MB. The run stops "
      "cleanly if the disk fills, but free space first",
      static_cast<double>(available_bytes) / 1e6, where, bytes_needed / 1e6);
}

namespace {

// A plan that does not fit the rig is refused before a run is opened (a plan without a tare only
// gets a warning from check_plan).
void refuse_if_unfit(const Plan& plan, const profile::RigProfile& rig) {
  const auto problems = check_plan(plan, rig);
  for (const auto& p : problems)
    if (p.find("no tare") == std::string::npos) throw std::invalid_argument("the plan does not fit the rig: " + p);
}

}  // namespace

RunOutcome execute_plan(const Plan& plan, const profile::RigProfile& rig, daq::Amplifier& amplifier, daq::Drive& drive,
                        store::Store& store, Operator& op, RunObserver* observer, const EngineOptions& options) {
  refuse_if_unfit(plan, rig);

  store.mark_unfinished_runs_aborted();
  store::RunStart start;
  start.rig = rig.id;
  start.profile_text = rig.toml_text;
  start.profile_sha256 = rig.sha256;
  start.plan_text = plan.toml_text;
  start.material = plan.material;
  start.moisture_pct = plan.moisture_pct;
  start.operator_name = plan.operator_name;
  start.seed = options.seed;
  start.metadata_json = options.metadata_json;
  RunOutcome outcome;
  outcome.run = store.begin_run(start);

  std::optional<Engine> engine;
  try {
    engine.emplace(plan, rig, amplifier, drive, store, op, observer, options, outcome.run);
    std::error_code ec;
    const auto space = std::filesystem::space(std::filesystem::absolute(store.file()).parent_path(), ec);
    if (const auto warning = ec ? std::nullopt : disk_space_warning(plan, rig, store.file().string(), space.available))
      engine->event(event::DiskSpace{*warning});
    engine->run();
  } catch (const RunStopped& stop) {
    outcome.status = stop.status;
    outcome.reason = stop.what();
  } catch (const std::exception& e) {
    outcome.status = store::ExitStatus::failed;
    outcome.reason = e.what();
  }
  if (engine) {
    // Whatever happened, the drive is inhibited before anything else is attempted.
    if (outcome.status != store::ExitStatus::success) {
      const auto inhibit = engine->inhibit_now();
      try {
        engine->event(
            event::DriveInhibited{inhibit.acknowledged, inhibit.broadcast_sent, inhibit.problem, outcome.reason});
      } catch (const std::exception&) {
        // The store itself may be what failed (a full disk): the stop record below says so if it can.
      }
      try {
        engine->publish_stopped(outcome.reason);
      } catch (const std::exception&) {
        // A display that fails must not keep the stop record from being written.
      }
    }
    outcome.rows = static_cast<std::uint64_t>(engine->rows());
    outcome.gaps = engine->gaps();
  }
  try {
    store.end_run(outcome.run,
                  store::RunStop{outcome.status, outcome.reason.empty() ? "plan complete" : outcome.reason, ""});
  } catch (const std::exception& e) {
    outcome.reason += std::string(outcome.reason.empty() ? "" : "; ") +
                      "the stop record could not be written: " + e.what() +
                      " (the next open of the store marks the run aborted; every committed block is intact)";
  }
  return outcome;
}

RunOutcome execute_plan(const Plan& plan, const profile::RigProfile& rig, daq::Transport& amplifier_link,
                        daq::Transport& drive_link, store::Store& store, Operator& op, RunObserver* observer,
                        const EngineOptions& options) {
  refuse_if_unfit(plan, rig);
  // The profile as the drivers read it (the amplifier's assumption overrides, the drive's codes):
  // refused here, before a run is opened, rather than after its start record.
  auto amp_config = daq::spider8::DriverConfig::from_profile(rig);
  amp_config.device_clock_scale = options.device_clock_scale;
  const auto drive_config = daq::lenze::DriverConfig::from_profile(rig.drive);
  daq::spider8::Spider8Amplifier amplifier(amplifier_link, std::move(amp_config));
  daq::lenze::LenzeDrive drive(drive_link, drive_config);
  return execute_plan(plan, rig, amplifier, drive, store, op, observer, options);
}

}  // namespace rheo::run
