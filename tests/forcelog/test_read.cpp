#include <catch2/catch.hpp>
#include <functional>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "forcelog/columns.hpp"
#include "forcelog/detail/line_reader.hpp"
#include "forcelog/read.hpp"

using namespace rheo::forcelog;

namespace {

std::string fixture(const std::string& name) { return std::string(RHEO_SOURCE_DIR) + "/tests/forcelog/data/" + name; }

// The message of the InputError that reading `name` raises, with its location checked.
std::string error_of(const std::string& name, std::size_t line, const std::string& field) {
  try {
    read_forcelog(fixture(name));
  } catch (const rheo::InputError& e) {
    CHECK(e.where().file == fixture(name));
    CHECK(e.where().line == line);
    CHECK(e.where().field == field);
    return e.what();
  }
  FAIL("no InputError for " << name);
  return {};
}

ForceLog read_text(const std::string& text, const ReadOptions& options = {}) {
  std::istringstream in(text);
  return read_forcelog(in, "mem.csv", options);
}

std::string text_error(const std::string& text) {
  try {
    read_text(text);
  } catch (const rheo::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string head = "# format: rheo-forcelog/1\n# rig: opalinski-2016\n# sample_rate_hz: 50\n";
const std::string columns = "t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase\n";

}  // namespace

TEST_CASE("a log with optional and extra columns reads into its values", "[forcelog]") {
  const auto log = read_forcelog(fixture("good.csv"));
  CHECK(log.source == fixture("good.csv"));
  CHECK(log.rig == "opalinski-2016");
  CHECK(log.sample_rate_hz == 50);
  CHECK(log.material == "semolina");
  CHECK(log.moisture_pct == 14.5);
  CHECK_FALSE(log.speed_is_measured);
  REQUIRE(log.metadata.size() == 7);
  CHECK(log.metadata[6] == std::pair<std::string, std::string>{"lab_room", "B-112"});
  CHECK(*log.find_metadata("operator") == "AK");
  CHECK(log.columns == std::vector<std::string>{"t_s", "Fn_N", "Ft_N", "delta_mm", "n_rpm", "phase", "setpoint_rpm",
                                                "rep", "temp_c", "comment"});
  REQUIRE(log.rows() == 4);
  CHECK(log.t_s == std::vector<double>{0, 0.02, 0.04, 0.06});
  CHECK(log.Fn_N == std::vector<double>{12.5, 12.75, -1.5e-3, 2});
  CHECK(log.Ft_N == std::vector<double>{3.25, 3.5, 3.75, 0.5});
  CHECK(log.delta_mm == std::vector<double>{9.01, 9.02, 9, 9});
  CHECK(log.n_rpm == std::vector<double>{0, 10.1, 10, 10});
  CHECK(log.phase == std::vector<Phase>{Phase::idle, Phase::work, Phase::work, Phase::tare});
  CHECK(log.setpoint_rpm == std::vector<double>{0, 10, 10, 10});
  CHECK(log.rep == std::vector<std::int32_t>{1, 1, 1, 2});
  REQUIRE(log.extra.size() == 2);
  CHECK(log.extra[0].first == "temp_c");
  CHECK(log.extra[0].second == std::vector<std::string>{"21.5", "21.5", "21.6", "21.6"});
  CHECK(log.extra[1].first == "comment");
  CHECK(log.extra[1].second == std::vector<std::string>{"start", "", "plate down", "lifted"});
  CHECK(log.skipped_rows == 0);
}

// The spec's error cases (docs/reference/forcelog-csv-v1.md, "Errors"), one fixture each.
TEST_CASE("spec error: missing required key", "[forcelog][errors]") {
  CHECK_THAT(error_of("missing-key-rig.csv", 3, "rig"),
             Catch::Equals(fixture("missing-key-rig.csv") +
                           ":3: 'rig': missing required metadata key; expected a line '# rig: ...' before the header"));
}

TEST_CASE("spec error: missing required column", "[forcelog][errors]") {
  CHECK_THAT(error_of("missing-column-n_rpm.csv", 4, "n_rpm"),
             Catch::Equals(fixture("missing-column-n_rpm.csv") +
                           ":4: 'n_rpm': missing required column (rotational speed of the cell); the header has "
                           "t_s,Fn_N,Ft_N,delta_mm,phase"));
}

TEST_CASE("spec error: non-numeric value", "[forcelog][errors]") {
  CHECK_THAT(error_of("non-numeric-Fn_N.csv", 7, "Fn_N"),
             Catch::Equals(fixture("non-numeric-Fn_N.csv") + ":7: 'Fn_N': expected a finite number in N, got 'abc'"));
}

TEST_CASE("spec error: non-finite value", "[forcelog][errors]") {
  CHECK_THAT(error_of("non-finite-Ft_N.csv", 6, "Ft_N"),
             Catch::Equals(fixture("non-finite-Ft_N.csv") +
                           ":6: 'Ft_N': expected a finite number in N, got the non-finite value 'nan'"));
  CHECK_THAT(text_error(head + columns + "0,inf,1,1,1,work\n"),
             Catch::Equals("mem.csv:5: 'Fn_N': expected a finite number in N, got the non-finite value 'inf'"));
  CHECK_THAT(text_error(head + columns + "0,1,1,1e999,1,work\n"),
             Catch::Contains("mem.csv:5: 'delta_mm': expected a finite number in mm, got '1e999'"));
}

TEST_CASE("spec error: wrong number of fields", "[forcelog][errors]") {
  CHECK_THAT(error_of("too-few-fields.csv", 8, "phase"),
             Catch::Equals(fixture("too-few-fields.csv") +
                           ":8: 'phase': expected 6 fields (t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase), got 5: no field for "
                           "column 'phase'"));
  CHECK_THAT(error_of("too-many-fields.csv", 5, "field 7"),
             Catch::Equals(fixture("too-many-fields.csv") +
                           ":5: 'field 7': expected 6 fields (t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase), got 7"));
}

TEST_CASE("spec error: time that does not increase", "[forcelog][errors]") {
  CHECK_THAT(error_of("time-not-increasing.csv", 7, "t_s"),
             Catch::Equals(fixture("time-not-increasing.csv") +
                           ":7: 't_s': expected a time greater than the previous row's 0.02 s (line 6), got '0.02'"));
}

TEST_CASE("spec error: unknown phase", "[forcelog][errors]") {
  CHECK_THAT(
      error_of("unknown-phase.csv", 6, "phase"),
      Catch::Equals(fixture("unknown-phase.csv") + ":6: 'phase': expected 'work', 'tare' or 'idle', got 'Work'"));
}

TEST_CASE("spec error: unknown rig", "[forcelog][errors]") {
  CHECK_THAT(error_of("unknown-rig.csv", 2, "rig"),
             Catch::StartsWith(fixture("unknown-rig.csv") +
                               ":2: 'rig': unknown rig 'no-such-rig': expected a profile no-such-rig.toml in ") &&
                 Catch::Contains("hw-profiles"));
}

TEST_CASE("metadata errors name the line and key", "[forcelog][errors]") {
  CHECK_THAT(text_error("# format: rheo-forcelog/2\n"),
             Catch::Equals("mem.csv:1: 'format': expected 'rheo-forcelog/1', got 'rheo-forcelog/2'"));
  CHECK_THAT(text_error(head + "# rig: opalinski-2016\n"),
             Catch::Equals("mem.csv:4: 'rig': key given twice (first at line 2); expected each key once"));
  CHECK_THAT(text_error("# format: rheo-forcelog/1\n# sample_rate_hz: fifty\n"),
             Catch::Equals("mem.csv:2: 'sample_rate_hz': expected a positive sample rate in Hz, got 'fifty'"));
  CHECK_THAT(text_error("# format: rheo-forcelog/1\n# sample_rate_hz: -5\n"),
             Catch::Equals("mem.csv:2: 'sample_rate_hz': expected a positive sample rate in Hz, got '-5'"));
  CHECK_THAT(
      text_error(head + "# moisture_pct: 140\n"),
      Catch::Equals("mem.csv:4: 'moisture_pct': expected a moisture content between 0 and 100 % w/w, got '140'"));
  CHECK_THAT(text_error(head + "# speed_source: guessed\n"),
             Catch::Equals("mem.csv:4: 'speed_source': expected 'setpoint' or 'measured', got 'guessed'"));
  CHECK_THAT(
      text_error(head + "# Operator: AK\n"),
      Catch::Equals("mem.csv:4: 'Operator': expected a metadata key in lower case with underscores, got 'Operator'"));
  CHECK_THAT(text_error(head + "#operator: AK\n"),
             Catch::Equals("mem.csv:4: expected a metadata line '# key: value', got '#operator: AK'"));
  CHECK_THAT(text_error(head + "# just a comment\n"),
             Catch::Equals("mem.csv:4: expected a metadata line '# key: value', got '# just a comment'"));
  CHECK_THAT(text_error("# format: rheo-forcelog/1\n# rig: ../etc/passwd\n"),
             Catch::Contains("mem.csv:2: 'rig': expected a rig profile id"));
  CHECK_THAT(text_error(""),
             Catch::Equals("mem.csv:1: expected the metadata block and a header line, got an empty file"));
  CHECK_THAT(
      text_error(head),
      Catch::Equals("mem.csv:3: expected a header line (column names) after the metadata block, got end of file"));
}

TEST_CASE("header errors name the line and column", "[forcelog][errors]") {
  CHECK_THAT(text_error(head + "t_s,Fn_N,Ft_N,Fn_N,delta_mm,n_rpm,phase\n"),
             Catch::Equals("mem.csv:4: 'Fn_N': column given twice; expected each column once"));
  CHECK_THAT(text_error(head + "t_s,Fn_N,,Ft_N,delta_mm,n_rpm,phase\n"),
             Catch::Equals("mem.csv:4: expected a column name at position 3, got an empty field"));
}

TEST_CASE("row errors in optional columns and blank lines", "[forcelog][errors]") {
  const std::string with_rep = head + "t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase,rep,drive_freq_hz\n";
  CHECK_THAT(text_error(with_rep + "0,1,1,1,1,work,1.5,3\n"),
             Catch::Equals("mem.csv:5: 'rep': expected a repetition index (a whole number >= 1), got '1.5'"));
  CHECK_THAT(text_error(with_rep + "0,1,1,1,1,work,0,3\n"),
             Catch::Equals("mem.csv:5: 'rep': expected a repetition index (a whole number >= 1), got '0'"));
  CHECK_THAT(text_error(with_rep + "0,1,1,1,1,work,1,3 Hz\n"),
             Catch::Equals("mem.csv:5: 'drive_freq_hz': expected a finite number in Hz, got '3 Hz'"));
  CHECK_THAT(text_error(head + columns + "0,1,1,1,1,work\n\n1,1,1,1,1,work\n"),
             Catch::Equals("mem.csv:6: 't_s': empty line inside the data; expected a row of 6 fields"));
  CHECK_THAT(text_error(head + columns + "0,1,1,1,1,work\n1,1.2.3,1,1,1,work\n"),
             Catch::Equals("mem.csv:6: 'Fn_N': expected a finite number in N, got '1.2.3'"));
  CHECK_THAT(text_error(head + columns + "0,1,1,1,1,work\n1,,1,1,1,work\n"),
             Catch::Equals("mem.csv:6: 'Fn_N': expected a finite number in N, got ''"));
}

TEST_CASE("skipping bad rows is on request only, and counted with reasons", "[forcelog]") {
  const std::string text = head + columns +
                           "0,1,1,1,1,work\n"
                           "0.5,x,1,1,1,work\n"  // line 6: not a number
                           "1,1,1,1,1,work\n"
                           "0.9,1,1,1,1,work\n"  // line 8: time goes back
                           "2,1,1,1\n"           // line 9: too few fields
                           "3,1,1,1,1,lifted\n"  // line 10: unknown phase
                           "4,2,2,2,2,tare\n";
  CHECK_THROWS_AS(read_text(text), rheo::InputError);
  const auto log = read_text(text, {.skip_bad_rows = true, .max_skip_messages = 3});
  CHECK(log.rows() == 3);
  CHECK(log.t_s == std::vector<double>{0, 1, 4});
  CHECK(log.phase == std::vector<Phase>{Phase::work, Phase::work, Phase::tare});
  CHECK(log.skipped_rows == 4);
  REQUIRE(log.skipped_reasons.size() == 3);
  CHECK(log.skipped_reasons[0] == "mem.csv:6: 'Fn_N': expected a finite number in N, got 'x'");
  CHECK_THAT(log.skipped_reasons[1],
             Catch::StartsWith("mem.csv:8: 't_s': expected a time greater than the previous row's 1 s (line 7)"));
  CHECK_THAT(log.skipped_reasons[2], Catch::StartsWith("mem.csv:9: 'n_rpm': expected 6 fields"));
  // Metadata and header errors are never skipped.
  CHECK_THROWS_WITH(read_text("# format: x\n", {.skip_bad_rows = true}), Catch::Contains("'format'"));
}

TEST_CASE("CRLF line ends, a BOM, blanks around fields, a leading '+', trailing blank lines", "[forcelog]") {
  const std::string text =
      "\xEF\xBB\xBF# format: rheo-forcelog/1\r\n# rig: opalinski-2016\r\n# sample_rate_hz: 10\r\n"
      "t_s, Fn_N ,Ft_N,delta_mm,n_rpm,phase\r\n"
      "0, +1.25 ,2,3,4,work\r\n"
      "0.1,1e2,2,3,4,idle\r\n\r\n\n";
  const auto log = read_text(text);
  CHECK(log.columns[1] == "Fn_N");
  CHECK(log.Fn_N == std::vector<double>{1.25, 100});
  CHECK(log.phase.back() == Phase::idle);
  CHECK(log.metadata.front().first == "format");
  CHECK_THAT(text_error(head + columns + "0,+-1,1,1,1,work\n"), Catch::Contains("got '+-1'"));
}

TEST_CASE("lines are found across chunk boundaries and longer than a chunk", "[forcelog]") {
  const std::string text = "ab\ncdefghijklmnopqrstuvwxyz\r\n\nlast";
  std::size_t at = 0;
  rheo::forcelog::detail::LineReader lines(
      [&](char* buffer, std::size_t size) {
        const std::size_t n = std::min<std::size_t>({size, 3, text.size() - at});
        text.copy(buffer, n, at);
        at += n;
        return n;
      },
      4);
  std::vector<std::string> got;
  std::string_view line;
  while (lines.next(line)) got.emplace_back(line);
  CHECK(got == std::vector<std::string>{"ab", "cdefghijklmnopqrstuvwxyz", "", "last"});
  CHECK(lines.line_number() == 4);
}

TEST_CASE("a file that cannot be opened is an input error naming it", "[forcelog][errors]") {
  CHECK_THROWS_WITH(read_forcelog(fixture("no-such-file.csv")),
                    Catch::StartsWith(fixture("no-such-file.csv") + ": cannot open: "));
}
