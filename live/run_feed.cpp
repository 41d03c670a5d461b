#include "live/run_feed.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "reduction/equations.hpp"

namespace rheo::live {

using nlohmann::json;

RunFeed::RunFeed(LiveFeed& feed, const profile::RigProfile& rig, bool with_tare)
    : feed_(feed), rig_(rig), with_tare_(with_tare) {}

void RunFeed::on_status(const run::EngineStatus& s) {
  StatusFrame frame;
  frame.phase = std::string(run::to_string(s.phase));
  frame.setpoint_rpm = s.setpoint_rpm;
  frame.rep = s.rep;
  frame.reps_total = s.reps_total;
  // The engine counts the step it is in; the view counts the steps completed.
  const bool finished = s.phase == run::StatusPhase::done;
  frame.step = finished ? s.steps_total : (s.step > 0 ? s.step - 1 : 0);
  frame.steps_total = s.steps_total;
  frame.time_to_steady_s = s.time_to_steady_s;
  frame.message = s.message;
  feed_.publish_status(frame);
}

void RunFeed::on_samples(const std::vector<run::LiveSample>& samples) {
  frames_.clear();
  frames_.reserve(samples.size());
  for (const auto& s : samples) frames_.push_back({s.t_s, s.Fn_N, s.Ft_N, s.delta_mm, s.n_rpm});
  feed_.publish_samples(frames_);
}

void RunFeed::on_event(run::EventKind kind, const std::string& payload_json) {
  const std::string text = describe_event(kind, payload_json);
  if (!text.empty()) feed_.publish_event(std::string(run::to_string(kind)), text);
}

void RunFeed::on_segment(const std::string& phase, double setpoint_rpm, int rep, double Fn_N, double Ft_N,
                         double delta_mm, double n_rpm) {
  if (phase == "work") {
    const Work work{Fn_N, Ft_N, delta_mm, n_rpm};
    if (with_tare_)
      waiting_for_tare_[{rep, setpoint_rpm}] = work;
    else
      publish_point(setpoint_rpm, rep, work, 0, 0);
    return;
  }
  if (phase != "tare") return;
  const auto it = waiting_for_tare_.find({rep, setpoint_rpm});
  if (it == waiting_for_tare_.end()) return;  // a tare speed without a working speed: nothing to correct
  publish_point(setpoint_rpm, rep, it->second, Fn_N, Ft_N);
  waiting_for_tare_.erase(it);
}

void RunFeed::publish_point(double setpoint_rpm, int rep, const Work& work, double tare_Fn_N, double tare_Ft_N) {
  reduction::CellReadings readings;
  readings.Fn_N = work.Fn_N;
  readings.Ft_N = work.Ft_N;
  readings.tare_Fn_N = tare_Fn_N;
  readings.tare_Ft_N = tare_Ft_N;
  readings.bed_height_mm = work.delta_mm;
  readings.speed_rpm = work.n_rpm;
  // Eqs. 1-4 of Opalinski et al. (2016) on the segment's steady means.
  const auto stresses = reduction::cell_stresses(rig_.geometry, readings);
  PointFrame point;
  point.setpoint_rpm = setpoint_rpm;
  point.rep = rep;
  point.gamma_dot_per_s = stresses.gamma_dot_per_s;
  point.tau_Pa = stresses.tau_Pa;
  point.sigma_Pa = stresses.sigma_Pa;
  point.ratio = stresses.sigma_Pa != 0 ? stresses.tau_Pa / stresses.sigma_Pa : 0;
  feed_.publish_point(point);
  ++points_published_;
}

std::string describe_event(run::EventKind kind, const std::string& payload_json) {
  using run::EventKind;
  namespace event = run::event;
  if (kind == EventKind::speed_set || kind == EventKind::phase) return "";
  const json p = json::parse(payload_json, nullptr, /*allow_exceptions=*/false);
  if (p.is_discarded() || !p.is_object()) return payload_json;
  try {
    switch (kind) {
      case EventKind::steady: {
        const auto e = p.get<event::Steady>();
        return fmt::format("steady at {:g} rpm after {:.0f} s", e.setpoint_rpm, e.after_s);
      }
      case EventKind::not_steady: {
        const auto e = p.get<event::NotSteady>();
        return fmt::format("not steady at {:g} rpm after {:.0f} s", e.setpoint_rpm, e.after_s);
      }
      case EventKind::prompt_done: {
        const auto e = p.get<event::PromptDone>();
        return fmt::format("done: {} (δ = {:.3f} mm)", e.message, e.bed_height_mm);
      }
      case EventKind::speed_estimate: {
        const auto e = p.get<event::SpeedEstimate>();
        return fmt::format("the drive's speed estimate is {:.1f} rpm at a setpoint of {:g} rpm ({:+.1f} %)",
                           e.estimate_rpm, e.setpoint_rpm, e.error_pct);
      }
      case EventKind::drive_fault: {
        const auto e = p.get<event::DriveFault>();
        return fmt::format("drive fault {}: {}", e.fault, e.meaning);
      }
      case EventKind::drive_enabled:
        return fmt::format("drive enabled (address {})", p.get<event::DriveEnabled>().address);
      case EventKind::drive_stopped:
        return fmt::format("drive stopped and inhibited ({})",
                           p.get<event::DriveStopped>().acknowledged ? "acknowledged" : "broadcast, not acknowledged");
      case EventKind::amplifier: {
        const auto e = p.get<event::Amplifier>();
        return fmt::format("amplifier {} at {:g} Hz", e.identity, e.rate_hz);
      }
      case EventKind::drive_inhibited:
        if (p.contains("reason") && p["reason"].is_string())
          return "drive inhibited: " + p.get<event::DriveInhibited>().reason;
        break;
      default:
        break;
    }
  } catch (const json::exception&) {
    // A payload of another shape (a store written by another version): shown as it is below.
  }
  if (p.contains("message") && p["message"].is_string()) return p["message"].get<std::string>();
  return p.dump();
}

std::string describe_engine_event(const std::string& kind, const std::string& payload_json) {
  if (const auto known = run::event_kind_from_string(kind)) return describe_event(*known, payload_json);
  const json p = json::parse(payload_json, nullptr, /*allow_exceptions=*/false);
  if (p.is_discarded() || !p.is_object()) return payload_json;
  if (p.contains("message") && p["message"].is_string()) return p["message"].get<std::string>();
  return p.dump();
}

}  // namespace rheo::live
