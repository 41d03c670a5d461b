// bench/reduction_throughput: how fast a force log is reduced, set beside the ceiling — the time
// it takes merely to read the same file line by line.
//
//   reduction_throughput LOG [--repeat N] [--only STAGE]
//
// Prints, for each stage, the best wall time of N runs, the process CPU time of that run (all
// threads: the reader faults its columns in on a second thread) and the rows per second:
//   read_lines    std::getline over the file (the ceiling: no parsing at all)
//   fresh_memory  writing as many bytes as the parsed log holds into newly allocated memory (what
//                 the kernel's page zeroing costs on this machine; part of every parse)
//   parse         forcelog::read_forcelog (validating reader, every field converted)
//   reduce        reduction::reduce_log on the parsed log (segments, steady windows, Eqs. 1-4)
//   end_to_end    parse + reduce, the whole log in memory (what `rheo reduce` does)
//   parse_rows    forcelog::read_forcelog_rows: the same reader, every field converted and
//                 checked, the rows handed out a block at a time and dropped (no log in memory)
//   stream        reduction::reduce_forcelog_file: read + reduce in one pass, the rows never
//                 all in memory; its result is checked to be reduce_log's
// then the throughput ratios to the ceiling and the load average before and after. The stages
// run one after the other in one process, so each ratio compares runs under the same load.
// --only parse|reduce|parse_rows|stream runs that stage (and what it needs) alone, for a profiler.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <vector>

#include "forcelog/read.hpp"
#include "profile/rig_profile.hpp"
#include "reduction/reduce.hpp"
#include "reduction/stream.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

struct Timing {
  double wall_s = 1e300;
  double cpu_s = 0;  // of the run with the best wall time
};

template <typename F>
Timing best_of(int repeat, F&& f) {
  Timing best;
  for (int i = 0; i < repeat; ++i) {
    const double c0 = cpu_now();
    const auto t0 = Clock::now();
    f();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (wall < best.wall_s) {
      best = {wall, cpu_now() - c0};
    }
  }
  return best;
}

std::string load_average() {
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) != 3) {
    return "unknown";
  }
  return fmt::format("{:.2f} {:.2f} {:.2f}", load[0], load[1], load[2]);
}

std::size_t log_bytes(const rheo::forcelog::ForceLog& log) {
  std::size_t bytes = (log.t_s.size() + log.Fn_N.size() + log.Ft_N.size() + log.delta_mm.size() + log.n_rpm.size() +
                       log.setpoint_rpm.size()) *
                          sizeof(double) +
                      log.rep.size() * sizeof(std::int32_t) + log.phase.size();
  for (const auto& [name, text] : log.extra) {
    bytes += text.bytes().size() + text.ends().size() * sizeof(text.ends()[0]);
  }
  return bytes;
}

// Counts the rows it is given, and nothing else.
class DropRows final : public rheo::forcelog::RowSink {
 public:
  void begin(const rheo::forcelog::ForceLog&) override {}
  void rows(const rheo::forcelog::RowBlock& block) override { rows_ += block.rows; }
  std::size_t rows_ = 0;
};

std::size_t parse_rows(const std::string& path) {
  DropRows drop;
  (void)rheo::forcelog::read_forcelog_rows(path, drop);
  return drop.rows_;
}

rheo::reduction::LogReduction stream(const std::string& path) {
  return rheo::reduction::reduce_forcelog_file(
             path, [](const rheo::forcelog::ForceLog& header) { return rheo::profile::resolve_profile(header.rig); })
      .reduction;
}

// The numbers of two reductions, bit for bit (every repetition's stresses and every point's τ).
bool same_numbers(const rheo::reduction::LogReduction& a, const rheo::reduction::LogReduction& b) {
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  if (a.repetitions.size() != b.repetitions.size() || a.points.size() != b.points.size() ||
      a.segments.size() != b.segments.size() || a.warnings != b.warnings) {
    return false;
  }
  for (std::size_t i = 0; i < a.repetitions.size(); ++i) {
    const auto &x = a.repetitions[i].stresses, &y = b.repetitions[i].stresses;
    if (bits(x.tau_Pa) != bits(y.tau_Pa) || bits(x.sigma_Pa) != bits(y.sigma_Pa) ||
        bits(x.gamma_dot_per_s) != bits(y.gamma_dot_per_s) || a.repetitions[i].rep != b.repetitions[i].rep) {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    if (bits(a.points[i].tau_Pa.mean) != bits(b.points[i].tau_Pa.mean) ||
        bits(a.points[i].ratio.mean) != bits(b.points[i].ratio.mean)) {
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Reduction throughput against the line-reading ceiling"};
  std::string path;
  std::string only;
  int repeat = 3;
  app.add_option("LOG", path, "a rheo-forcelog/1 file (make one with bench/run_reduction_bench.sh)")->required();
  app.add_option("--repeat", repeat, "runs per stage; the best is reported")->capture_default_str();
  app.add_option("--only", only, "run one stage alone (for a profiler)")
      ->check(CLI::IsMember({"parse", "reduce", "parse_rows", "stream"}));
  CLI11_PARSE(app, argc, argv);
  try {
    const std::string load_before = load_average();
    if (only == "parse") {
      const auto t = best_of(repeat, [&] { (void)rheo::forcelog::read_forcelog(path); });
      fmt::print("parse {:.3f} s (cpu {:.3f} s)\n", t.wall_s, t.cpu_s);
      return 0;
    }
    if (only == "parse_rows") {
      const auto t = best_of(repeat, [&] { (void)parse_rows(path); });
      fmt::print("parse_rows {:.3f} s (cpu {:.3f} s)\n", t.wall_s, t.cpu_s);
      return 0;
    }
    if (only == "stream") {
      const auto t = best_of(repeat, [&] { (void)stream(path); });
      fmt::print("stream {:.3f} s (cpu {:.3f} s)\n", t.wall_s, t.cpu_s);
      return 0;
    }
    std::size_t lines = 0;
    const auto read = best_of(repeat, [&] {
      std::ifstream in(path);
      std::string line;
      lines = 0;
      while (std::getline(in, line)) ++lines;
    });
    rheo::forcelog::ForceLog log;
    const auto parse = best_of(only.empty() ? repeat : 1, [&] { log = rheo::forcelog::read_forcelog(path); });
    const std::size_t bytes = log_bytes(log);
    const auto fresh = best_of(only.empty() ? repeat : 0, [&] {
      std::vector<char> memory(bytes);  // zero-filled: every page written once
      if (memory[bytes / 2] != 0) std::abort();
    });
    const auto rig = rheo::profile::resolve_profile(log.rig);
    rheo::reduction::LogReduction reduced;
    const auto reduce = best_of(repeat, [&] { reduced = rheo::reduction::reduce_log(log, rig); });
    if (!only.empty()) {
      fmt::print("reduce {:.3f} s\n", reduce.wall_s);
      return 0;
    }
    log = {};  // the materialised log's memory back before the streaming stages
    std::size_t streamed_rows = 0;
    const auto rows_only = best_of(repeat, [&] { streamed_rows = parse_rows(path); });
    rheo::reduction::LogReduction streamed;
    const auto streaming = best_of(repeat, [&] { streamed = stream(path); });
    const double rows = static_cast<double>(streamed_rows);
    const Timing end_to_end{parse.wall_s + reduce.wall_s, parse.cpu_s + reduce.cpu_s};
    fmt::print("file        {} ({} lines, {} data rows, {:.0f} MB; parsed log {:.0f} MB)\n", path, lines, streamed_rows,
               static_cast<double>(std::filesystem::file_size(path)) / 1e6, static_cast<double>(bytes) / 1e6);
    fmt::print("{:<13} {:>9} {:>9} {:>14}\n", "stage", "best_s", "cpu_s", "rows_per_s");
    const auto line = [&](const char* name, const Timing& t) {
      fmt::print("{:<13} {:>9.3f} {:>9.3f} {:>14.0f}\n", name, t.wall_s, t.cpu_s, rows / t.wall_s);
    };
    line("read_lines", read);
    line("fresh_memory", fresh);
    line("parse", parse);
    line("reduce", reduce);
    line("end_to_end", end_to_end);
    line("parse_rows", rows_only);
    line("stream", streaming);
    fmt::print("parse / read_lines throughput ratio: {:.3f} (whole log in memory)\n", read.wall_s / parse.wall_s);
    fmt::print("parse_rows / read_lines throughput ratio: {:.3f} (aim >= 0.5)\n", read.wall_s / rows_only.wall_s);
    fmt::print("end_to_end / read_lines throughput ratio: {:.3f}\n", read.wall_s / end_to_end.wall_s);
    fmt::print("stream / read_lines throughput ratio: {:.3f}\n", read.wall_s / streaming.wall_s);
    fmt::print("end_to_end: {:.2f} M rows/s (whole log in memory)\n", rows / end_to_end.wall_s / 1e6);
    fmt::print("stream: {:.2f} M rows/s (aim >= 10); its result is reduce_log's bit for bit: {}\n",
               rows / streaming.wall_s / 1e6, same_numbers(streamed, reduced) ? "yes" : "NO");
    fmt::print("load average: {} before, {} after\n", load_before, load_average());
    fmt::print("points: {} setpoints, {} repetitions\n", reduced.points.size(), reduced.repetitions.size());
  } catch (const std::exception& e) {
    std::cerr << "reduction_throughput: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
