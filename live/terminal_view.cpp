#include "live/terminal_view.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ostream>

namespace rheo::live {
namespace {

std::string duration_text(const std::optional<double>& seconds) {
  if (!seconds || !std::isfinite(*seconds) || *seconds < 0) return "--";
  const auto s = static_cast<long long>(std::lround(*seconds));
  if (s < 60) return fmt::format("{} s", s);
  return fmt::format("{}m{:02}s", s / 60, s % 60);
}

const char* phase_colour(const std::string& phase) {
  if (phase == "work") return "\x1b[32m";
  if (phase == "tare") return "\x1b[33m";
  if (phase == "prompt") return "\x1b[1;36m";
  if (phase == "done") return "\x1b[1;32m";
  if (phase == "pause") return "\x1b[1;33m";
  if (phase == "stopped") return "\x1b[1;31m";
  return "\x1b[2m";
}

// What makes a new line worth printing in a log: a new step, not the ticking time to steady
// state nor a message that counts seconds ("waiting for steady state (12 s)").
bool same_step(const StatusFrame& a, const StatusFrame& b) {
  return a.phase == b.phase && a.setpoint_rpm == b.setpoint_rpm && a.rep == b.rep && a.reps_total == b.reps_total &&
         a.step == b.step && a.steps_total == b.steps_total;
}

constexpr const char* clear_line = "\r\x1b[2K";

}  // namespace

bool stdout_is_terminal() { return ::isatty(STDOUT_FILENO) == 1; }

std::string render_progress_bar(std::size_t step, std::size_t steps_total, std::size_t bar_width) {
  const std::size_t done = steps_total == 0 ? 0 : std::min(step, steps_total) * bar_width / steps_total;
  return "[" + std::string(done, '#') + std::string(bar_width - done, '-') + "]";
}

std::string render_status_line(const StatusFrame& s, const std::optional<SampleFrame>& latest, std::size_t bar_width) {
  const std::string reps =
      s.reps_total > 0 ? fmt::format("rep {}/{} ({} left)", s.rep, s.reps_total, std::max(0, s.reps_total - s.rep))
                       : std::string("rep -/-");
  const unsigned percent =
      s.steps_total == 0 ? 0u : static_cast<unsigned>(std::min(s.step, s.steps_total) * 100 / s.steps_total);
  std::string line = fmt::format("{:<7} {:6.1f} rpm  {}  steady in {}  {} {}/{} {:3}%", s.phase, s.setpoint_rpm, reps,
                                 duration_text(s.time_to_steady_s),
                                 render_progress_bar(s.step, s.steps_total, bar_width), s.step, s.steps_total, percent);
  if (s.phase == "prompt" && latest) line += fmt::format("  δ {:.3f} mm", latest->delta_mm);
  if (!s.message.empty()) line += "  " + s.message;
  return line;
}

TerminalView::TerminalView(LiveFeed& feed, std::ostream& out, TerminalViewOptions options)
    : out_(out),
      options_(options),
      // A terminal line needs the newest sample only (the live δ), not a curve.
      subscription_(feed.subscribe({.point_capacity = 256, .latest_sample_only = true, .with_history = false})) {}

TerminalView::~TerminalView() { stop(); }

void TerminalView::print_line(const std::string& line) {
  if (options_.ansi && line_open_) out_ << clear_line;
  out_ << line << '\n';
  line_open_ = false;
  if (options_.ansi && status_) shown_.clear();  // the status line has to be drawn again below
}

void TerminalView::refresh() {
  subscription_.take(batch_);
  if (!batch_.samples.empty()) latest_ = batch_.samples.back();
  for (const auto& point : batch_.points) {
    print_line(fmt::format("point  rep {}  {:.1f} rpm  γ̇ {:.2f} 1/s  τ {:.1f} Pa  σn {:.1f} Pa  τ/σn {:.3f}", point.rep,
                           point.setpoint_rpm, point.gamma_dot_per_s, point.tau_Pa, point.sigma_Pa, point.ratio));
  }
  for (const auto& event : batch_.events) {
    print_line(event.message.empty() ? fmt::format("[{}]", event.kind)
                                     : fmt::format("[{}] {}", event.kind, event.message));
  }
  if (options_.ansi) {
    if (!batch_.statuses.empty()) status_ = batch_.statuses.back();
    if (!status_) return;
    const std::string line = render_status_line(*status_, latest_, options_.bar_width);
    if (line == shown_ && line_open_) return;
    out_ << clear_line << phase_colour(status_->phase) << line.substr(0, 7) << "\x1b[0m" << line.substr(7);
    out_.flush();
    shown_ = line;
    line_open_ = true;
    return;
  }
  for (const auto& status : batch_.statuses) {
    const bool changed = !status_ || !same_step(*status_, status);
    status_ = status;
    if (changed) out_ << render_status_line(status, latest_, options_.bar_width) << '\n';
  }
  out_.flush();
}

void TerminalView::start() {
  if (thread_.joinable()) return;
  thread_ = std::jthread([this](std::stop_token stop) {
    while (!stop.stop_requested()) {
      refresh();
      std::this_thread::sleep_for(options_.refresh_interval);
    }
  });
}

void TerminalView::stop() {
  if (stopped_) return;
  stopped_ = true;
  if (thread_.joinable()) {
    thread_.request_stop();
    thread_.join();
  }
  refresh();
  if (options_.ansi && line_open_) {
    out_ << '\n';
    line_open_ = false;
  }
  out_.flush();
}

}  // namespace rheo::live
