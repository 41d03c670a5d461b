// The one-pass reduction of a file (reduction/stream.hpp) against reduce_log on the whole log read
// by read_forcelog: the same segments, windows, tares and numbers bit for bit, the same warnings
// and the same errors, with and without the typed optional columns.
#include <unistd.h>

#include <bit>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "examples/synthetic_rheometer.hpp"
#include "forcelog/read.hpp"
#include "forcelog/write.hpp"
#include "reduction/reduce.hpp"
#include "reduction/stream.hpp"

using namespace rheo;

namespace {

profile::RigProfile stream_rig() {
  return profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles" / "opalinski-2016.toml");
}

bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

void check_same(const reduction::ChannelMean& a, const reduction::ChannelMean& b) {
  CHECK(same(a.mean, b.mean));
  CHECK(same(a.sd, b.sd));
}

void check_same(const reduction::Summary& a, const reduction::Summary& b) {
  CHECK(a.n == b.n);
  CHECK(same(a.mean, b.mean));
  CHECK(same(a.sd, b.sd));
  CHECK(same(a.ci95_half.value_or(-1), b.ci95_half.value_or(-1)));
}

void check_same(const reduction::TareMatch& a, const reduction::TareMatch& b) {
  CHECK(same(a.Fn_N, b.Fn_N));
  CHECK(same(a.Ft_N, b.Ft_N));
  CHECK(a.same_repetition == b.same_repetition);
  CHECK(a.interpolated == b.interpolated);
  CHECK(same(a.t_mid_s, b.t_mid_s));
}

void check_same(const reduction::LogReduction& a, const reduction::LogReduction& b) {
  CHECK(a.source == b.source);
  CHECK(a.rig == b.rig);
  CHECK(a.material == b.material);
  CHECK(a.warnings == b.warnings);
  REQUIRE(a.segments.size() == b.segments.size());
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    const auto &x = a.segments[i], &y = b.segments[i];
    INFO("segment " << i);
    CHECK(x.segment.phase == y.segment.phase);
    CHECK(same(x.segment.setpoint_rpm, y.segment.setpoint_rpm));
    CHECK(x.segment.rep == y.segment.rep);
    CHECK(x.segment.first_row == y.segment.first_row);
    CHECK(x.segment.end_row == y.segment.end_row);
    CHECK(x.segment.leg == y.segment.leg);
    CHECK(x.segment.leg_number == y.segment.leg_number);
    CHECK(x.segment.visit_in_leg == y.segment.visit_in_leg);
    CHECK(same(x.t_begin_s, y.t_begin_s));
    CHECK(same(x.t_end_s, y.t_end_s));
    REQUIRE(x.steady.has_value() == y.steady.has_value());
    if (x.steady) {
      CHECK(x.steady->first == y.steady->first);
      CHECK(x.steady->end == y.steady->end);
    }
    CHECK(x.unsteady_reason == y.unsteady_reason);
    check_same(x.Fn_N, y.Fn_N);
    check_same(x.Ft_N, y.Ft_N);
    check_same(x.delta_mm, y.delta_mm);
    check_same(x.n_rpm, y.n_rpm);
  }
  REQUIRE(a.repetitions.size() == b.repetitions.size());
  for (std::size_t i = 0; i < a.repetitions.size(); ++i) {
    const auto &x = a.repetitions[i], &y = b.repetitions[i];
    CHECK(x.rep == y.rep);
    CHECK(same(x.stresses.tau_Pa, y.stresses.tau_Pa));
    CHECK(same(x.stresses.sigma_Pa, y.stresses.sigma_Pa));
    CHECK(same(x.stresses.gamma_dot_per_s, y.stresses.gamma_dot_per_s));
    CHECK(x.segment_index == y.segment_index);
    check_same(x.tare, y.tare);
  }
  REQUIRE(a.points.size() == b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const auto &x = a.points[i], &y = b.points[i];
    CHECK(same(x.setpoint_rpm, y.setpoint_rpm));
    check_same(x.tau_Pa, y.tau_Pa);
    check_same(x.sigma_Pa, y.sigma_Pa);
    check_same(x.ratio, y.ratio);
    check_same(x.gamma_dot_per_s, y.gamma_dot_per_s);
    check_same(x.bed_height_mm, y.bed_height_mm);
    check_same(x.tare, y.tare);
    CHECK(x.equation == y.equation);
  }
}

// A file that is removed when the test ends.
struct TempFile {
  explicit TempFile(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("rheo-stream-" + std::to_string(::getpid()) + "-" + name)) {}
  ~TempFile() { std::filesystem::remove(path); }
  std::filesystem::path path;
};

const reduction::RigOfLog from_header = [](const forcelog::ForceLog&) { return stream_rig(); };

}  // namespace

TEST_CASE("the one-pass reduction of a file is reduce_log's on the whole log, bit for bit", "[reduction]") {
  const auto r = stream_rig();
  examples::TestPlan plan;
  plan.repetitions = 2;
  plan.speeds_rpm = {5, 20, 100, 300};
  plan.sample_rate_hz = 25;  // segments of about a thousand rows: several blocks of the reader each
  auto log = examples::generate_log(r, {}, {}, plan, "semolina");
  reduction::ReduceOptions options;
  SECTION("with setpoint_rpm and rep") {}
  SECTION("without them: setpoints from the measured n_rpm, repetitions from the legs") {
    log.setpoint_rpm.clear();
    log.rep.clear();
    std::erase_if(log.columns, [](const std::string& c) { return c == "setpoint_rpm" || c == "rep"; });
    log.speed_is_measured = true;
    for (auto& [key, value] : log.metadata)
      if (key == "speed_source") value = "measured";
    options.skip_unsteady = true;  // the ramps' short segments, left out with a warning each
  }
  TempFile file("log.csv");
  forcelog::write_forcelog(log, file.path);
  const auto whole = forcelog::read_forcelog(file.path);
  const auto expected = reduction::reduce_log(whole, r, options);
  REQUIRE(expected.points.size() == plan.speeds_rpm.size());
  const auto streamed = reduction::reduce_forcelog_file(file.path, from_header, options);
  CHECK(streamed.header.rows() == 0);
  CHECK(streamed.header.columns == whole.columns);
  check_same(streamed.reduction, expected);
}

TEST_CASE("the one-pass reduction fails and skips where the reader does", "[reduction]") {
  const auto r = stream_rig();
  examples::TestPlan plan;
  plan.repetitions = 1;
  plan.speeds_rpm = {20, 100};
  auto log = examples::generate_log(r, {}, {}, plan, "semolina");
  std::ostringstream text;
  forcelog::write_forcelog(log, text);
  std::string csv = text.str();
  // Row 40 (line 40 past the header) gets a non-number for Ft_N.
  std::size_t at = csv.find("\nt_s,");
  for (int i = 0; i < 41; ++i) at = csv.find('\n', at + 1);
  const std::size_t field = csv.find(',', csv.find(',', at + 1) + 1) + 1;
  csv.replace(field, csv.find(',', field) - field, "x");
  TempFile file("bad.csv");
  std::ofstream(file.path, std::ios::binary) << csv;

  std::string expected;
  try {
    (void)forcelog::read_forcelog(file.path);
  } catch (const InputError& e) {
    expected = e.what();
  }
  REQUIRE_THAT(expected, Catch::Contains("'Ft_N': expected a finite number in N, got 'x'"));
  CHECK_THROWS_WITH(reduction::reduce_forcelog_file(file.path, from_header), expected);

  const forcelog::ReadOptions skip{.skip_bad_rows = true};
  const auto whole = forcelog::read_forcelog(file.path, skip);
  const auto streamed = reduction::reduce_forcelog_file(file.path, from_header, {}, skip);
  CHECK(streamed.header.skipped_rows == 1);
  CHECK(streamed.header.skipped_reasons == whole.skipped_reasons);
  check_same(streamed.reduction, reduction::reduce_log(whole, r));
}
