// The fast reader (mapped file, one-pass fields, Clinger's fast path for short numbers) against
// the reader it replaced (reference_reader.cpp, the old code kept verbatim) and against strtod:
// the same values bit for bit, the same errors at the same line and column.
#include <unistd.h>

#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "forcelog/columns.hpp"
#include "forcelog/detail/numbers.hpp"
#include "forcelog/read.hpp"
#include "forcelog/write.hpp"
#include "tests/forcelog/generated_log.hpp"
#include "tests/forcelog/reference_reader.hpp"

using namespace rheo::forcelog;

namespace {

const std::string log_head = "# format: rheo-forcelog/1\n# rig: opalinski-2016\n# sample_rate_hz: 50\n";

// What one read gives: the log, or the error's message and location.
struct Outcome {
  bool ok = false;
  ForceLog log;
  std::string message;
  rheo::InputLocation where;
};

template <typename Read>
Outcome outcome_of(Read read) {
  Outcome out;
  try {
    out.log = read();
    out.ok = true;
  } catch (const rheo::InputError& e) {
    out.message = e.what();
    out.where = e.where();
  }
  return out;
}

void check_same(const Outcome& fast, const Outcome& old) {
  REQUIRE(fast.ok == old.ok);
  if (fast.ok) {
    CHECK(identical(fast.log, old.log));
    CHECK(fast.log.skipped_rows == old.log.skipped_rows);
    CHECK(fast.log.skipped_reasons == old.log.skipped_reasons);
  } else {
    CHECK(fast.message == old.message);
    CHECK(fast.where.line == old.where.line);
    CHECK(fast.where.field == old.where.field);
  }
}

// Reads `text` from a stream (chunked) and from a file (mapped) with the fast reader, and from a
// stream with the old one, and checks that all three agree.
void check_against_reference(const std::string& text, const ReadOptions& options = {}) {
  const auto old = outcome_of([&] {
    std::istringstream in(text);
    return reference::read_forcelog(in, "t.csv", options);
  });
  const auto streamed = outcome_of([&] {
    std::istringstream in(text);
    return read_forcelog(in, "t.csv", options);
  });
  check_same(streamed, old);
  const auto path = std::filesystem::temp_directory_path() / ("rheo-fast-read-" + std::to_string(::getpid()) + ".csv");
  {
    std::ofstream out(path, std::ios::binary);
    out << text;
  }
  auto mapped = outcome_of([&] { return read_forcelog(path, options); });
  std::filesystem::remove(path);
  // The file name differs; the rest of each message must not.
  const auto rename = [&](std::string& message) {
    REQUIRE_THAT(message, Catch::StartsWith(path.string() + ":"));
    message = "t.csv" + message.substr(path.string().size());
  };
  if (!mapped.ok) {
    rename(mapped.message);
  }
  for (auto& reason : mapped.log.skipped_reasons) {
    rename(reason);
  }
  check_same(mapped, old);
}

std::string random_number(std::mt19937_64& random) {
  std::string s;
  switch (random() % 4) {
    case 0:
      s = "-";
      break;
    case 1:
      if (random() % 4 == 0) s = "+";
      break;
    default:
      break;
  }
  const int int_digits = 1 + static_cast<int>(random() % 12);
  for (int i = 0; i < int_digits; ++i) s += static_cast<char>('0' + random() % 10);
  if (random() % 4 != 0) {
    s += '.';
    const int frac_digits = 1 + static_cast<int>(random() % 14);
    for (int i = 0; i < frac_digits; ++i) s += static_cast<char>('0' + random() % 10);
  }
  if (random() % 5 == 0) {
    s += (random() % 2 != 0) ? 'e' : 'E';
    if (random() % 2 != 0) s += (random() % 2 != 0) ? '-' : '+';
    s += std::to_string(random() % 40);
  }
  return s;
}

}  // namespace

TEST_CASE("every number the fast path takes is the double strtod and from_chars give, bit for bit", "[forcelog]") {
  std::mt19937_64 random(13);
  std::uint64_t fast = 0;
  for (int i = 0; i < 300000; ++i) {
    std::string text = random_number(random);
    if (i % 3 == 0) {  // also the full-precision text of a random double, as the writer writes it
      double v;
      do v = std::bit_cast<double>(random());
      while (!std::isfinite(v));
      text = detail::shortest(v);
    }
    double scanned = 0;
    const char* end = detail::scan_number(text.data(), text.data() + text.size(), scanned);
    // The same number inside a row, with input after it (where scan_number reads eight bytes at a
    // time): it must stop at the comma with the same value.
    const std::string in_row = text + ",98765432109876543210";
    double scanned_in_row = 0;
    const char* end_in_row = detail::scan_number(in_row.data(), in_row.data() + in_row.size(), scanned_in_row);
    REQUIRE((end_in_row == nullptr) == (end == nullptr));
    double checked = 0;
    const auto status = detail::parse_double(text, checked);
    const std::string unsigned_text = text.starts_with('+') ? text.substr(1) : text;
    const double by_strtod = std::strtod(unsigned_text.c_str(), nullptr);
    if (end == nullptr) {
      // Only what the checking path refuses too may be refused (here: beyond the range of a double).
      CHECK(status != detail::NumberStatus::ok);
      continue;
    }
    ++fast;
    REQUIRE(end == text.data() + text.size());
    REQUIRE(end_in_row == in_row.data() + text.size());
    REQUIRE(std::bit_cast<std::uint64_t>(scanned_in_row) == std::bit_cast<std::uint64_t>(scanned));
    REQUIRE(status == detail::NumberStatus::ok);
    INFO(text);
    REQUIRE(std::bit_cast<std::uint64_t>(scanned) == std::bit_cast<std::uint64_t>(checked));
    REQUIRE(std::bit_cast<std::uint64_t>(scanned) == std::bit_cast<std::uint64_t>(by_strtod));
  }
  CHECK(fast > 290000);
  // Hard cases for the fast path's bounds: 2^53 and 2^53 + 1, 22 and 23 powers of ten, 19 and 20 digits.
  for (const std::string text : {"9007199254740992",
                                 "9007199254740993",
                                 "9007199254740993e22",
                                 "1e22",
                                 "1e23",
                                 "1e-22",
                                 "1e-23",
                                 "1234567890123456789",
                                 "12345678901234567890",
                                 "0.1",
                                 "-0",
                                 "4.9406564584124654e-324",
                                 "2.2250738585072011e-308",
                                 "1.7976931348623157e308",
                                 "0.000000000000000000000000000001",
                                 "123456789012345678901234567890e-10",
                                 "1234567.1234567",
                                 "-1234567.1234567",
                                 "12345678.1",
                                 "1.12345678",
                                 "+0.5",
                                 "7"}) {
    double scanned = 0, checked = 0;
    REQUIRE(detail::scan_number(text.data(), text.data() + text.size(), scanned) == text.data() + text.size());
    const std::string in_row = text + "\n1111111111111111111";
    double scanned_in_row = 0;
    REQUIRE(detail::scan_number(in_row.data(), in_row.data() + in_row.size(), scanned_in_row) ==
            in_row.data() + text.size());
    CHECK(std::bit_cast<std::uint64_t>(scanned_in_row) == std::bit_cast<std::uint64_t>(scanned));
    REQUIRE(detail::parse_double(text, checked) == detail::NumberStatus::ok);
    INFO(text);
    CHECK(std::bit_cast<std::uint64_t>(scanned) == std::bit_cast<std::uint64_t>(checked));
    CHECK(std::bit_cast<std::uint64_t>(scanned) == std::bit_cast<std::uint64_t>(std::strtod(text.c_str(), nullptr)));
  }
  double v = 0;
  // Not taken as a whole: nothing (nullptr), or a number that stops short of the end ("0x10").
  for (const std::string text : {"", "+", "-", "1.", ".5", "1e", "1e+", "nan", "inf", "0x10", "+-1", "1e999", "1 "}) {
    INFO(text);
    CHECK(detail::scan_number(text.data(), text.data() + text.size(), v) != text.data() + text.size());
    const std::string in_row = text + ",,,,,,,,,,,,,,,,,,,,";
    CHECK(detail::scan_number(in_row.data(), in_row.data() + in_row.size(), v) != in_row.data() + text.size());
  }
}

TEST_CASE("a field read between known bounds is what scan_number reads there, bit for bit", "[forcelog]") {
  // scan_field_number and scan_field_digits must take exactly the fields scan_number and
  // read_digits take when they stop at the field's end, and give the same value; short decimals
  // (their own path) are drawn most often, then random mutations of them.
  std::mt19937_64 random(29);
  const std::string alphabet = "0123456789.-+eE ,x\r";
  std::uint64_t own_path = 0;
  for (int i = 0; i < 200000; ++i) {
    std::string text = random_number(random);
    if (i % 2 == 0) {  // [+-]? d{1,4} ('.' d{1,4})?: the log's usual shape
      text.clear();
      if (random() % 5 == 0) text += random() % 2 != 0 ? "-" : "+";
      for (int k = static_cast<int>(random() % 5); k >= 0; --k) text += static_cast<char>('0' + random() % 10);
      if (random() % 4 != 0) {
        text += '.';
        for (int k = static_cast<int>(random() % 5); k >= 0; --k) text += static_cast<char>('0' + random() % 10);
      }
    }
    if (i % 5 == 0 && !text.empty()) {  // a byte replaced, dropped or added
      const auto at = random() % text.size();
      switch (random() % 3) {
        case 0:
          text[at] = alphabet[random() % alphabet.size()];
          break;
        case 1:
          text.erase(at, 1);
          break;
        default:
          text.insert(at, 1, alphabet[random() % alphabet.size()]);
          break;
      }
    }
    INFO("field '" << text << "'");
    const std::string row = text + ",12345678901234567890123";  // input after the field, as in a row
    const char* const begin = row.data();
    const char* const field_end = begin + text.size();
    const char* const end = begin + row.size();
    double by_scan = 0, by_field = 0;
    const bool scan_takes = detail::scan_number(begin, end, by_scan) == field_end;
    REQUIRE(detail::scan_field_number(begin, field_end, end, by_field) == scan_takes);
    if (scan_takes) {
      REQUIRE(std::bit_cast<std::uint64_t>(by_field) == std::bit_cast<std::uint64_t>(by_scan));
      own_path += text.size() <= 10 ? 1 : 0;
    }
    if (text.size() <= 8) {
      std::uint64_t digits_read = 0, digits_field = 0;
      const bool read_takes = !text.empty() && detail::read_digits(begin, end, digits_read) == field_end;
      REQUIRE(detail::scan_field_digits(begin, field_end, digits_field) == read_takes);
      if (read_takes) REQUIRE(digits_field == digits_read);
    }
  }
  CHECK(own_path > 80000);
}

TEST_CASE("a generated log reads exactly as the old reader read it, through a stream and a mapped file", "[forcelog]") {
  // Full-precision doubles (the writer's 17-digit shortest form, beyond the fast path) ...
  std::ostringstream out;
  write_forcelog(rheo::test::generated_log(20000, 3), out);
  check_against_reference(out.str());
  // ... and short decimals of every shape, as other programs write them.
  std::mt19937_64 random(5);
  std::string text = log_head + "t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase,setpoint_rpm,rep,drive_freq_hz,comment\n";
  for (int i = 0; i < 20000; ++i) {
    text += std::to_string(i) + "." + std::to_string(random() % 10) + "," + random_number(random) + "," +
            random_number(random) + "," + random_number(random) + "," + random_number(random) + "," +
            (i % 3 == 0   ? "work"
             : i % 3 == 1 ? "tare"
                          : "idle") +
            "," + random_number(random) + "," + std::to_string(1 + i / 1000) + "," + random_number(random) + "," +
            (i % 5 == 0 ? "" : "note " + std::to_string(i)) + "\n";
  }
  std::istringstream in(text);
  const auto log = read_forcelog(in, "t.csv");
  REQUIRE(log.rows() == 20000);
  check_against_reference(text);
}

TEST_CASE("the fast reader fails and skips exactly as the old one on mutated logs", "[forcelog][errors]") {
  // Rows of full-precision numbers (longer than 64 bytes: the field-by-field path) and rows of
  // short ones, as a DAQ writes them (under 64 bytes: the path that finds the separators first).
  const bool short_rows = GENERATE(false, true);
  std::ostringstream out;
  ForceLog base = rheo::test::generated_log(60, 9);
  const auto rounded = [](double v) { return std::round(v * 1000) / 1000; };
  for (std::size_t i = 0; i < base.rows(); ++i) {
    base.Fn_N[i] = rounded(base.Fn_N[i]);
    if (short_rows) {
      base.t_s[i] = rounded(0.02 * static_cast<double>(i));
      for (auto* column : {&base.Ft_N, &base.delta_mm, &base.n_rpm, &base.setpoint_rpm})
        (*column)[i] = rounded((*column)[i]);
    }
  }
  if (short_rows) {
    std::vector<std::string> freq, comment;
    for (std::size_t i = 0; i < base.rows(); ++i) {
      freq.push_back(detail::shortest(rounded(base.setpoint_rpm[i] * 2 * 19.6 / 60)));
      comment.emplace_back(base.extra[1].second[i]);
    }
    base.extra = {{"drive_freq_hz", freq}, {"comment", comment}};
  }
  write_forcelog(base, out);
  const std::string good = out.str();
  if (short_rows) {
    const auto last_row = good.substr(good.rfind('\n', good.size() - 2) + 1);
    INFO(last_row);
    REQUIRE(last_row.size() < 64);
  }
  std::mt19937 random(short_rows ? 2028 : 2027);
  const std::string alphabet = ",\n\r#: .-+eE0123456789abcnaifworktdl\t";
  for (int trial = 0; trial < 400; ++trial) {
    std::string text = good;
    const int edits = 1 + static_cast<int>(random() % 3);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = good.size() / 3 + random() % (text.size() - good.size() / 3);  // mostly in the rows
      switch (random() % 3) {
        case 0:
          text[at] = alphabet[random() % alphabet.size()];
          break;
        case 1:
          text.insert(at, 1, alphabet[random() % alphabet.size()]);
          break;
        case 2:
          text.erase(at, 1);
          break;
      }
    }
    check_against_reference(text);
    check_against_reference(text, {.skip_bad_rows = true, .max_skip_messages = 5});
  }
}

TEST_CASE("line ends: CRLF, a last line without a newline, blank lines at the end and inside", "[forcelog]") {
  const std::string rows = "0,1.5,2,3,4,work\n0.02,1.25,2,3,4,tare\n0.04,-1e-3,2,3,4,idle";
  for (const std::string& text :
       {log_head + "t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase\n" + rows,
        log_head + "t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase\n" + rows + "\n\n\r\n",
        log_head + "t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase\n" + rows + "\r\n",
        log_head + "t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase\n0,1.5,2,3,4,work\r\n0.02,1,2,3,4,tare"}) {
    check_against_reference(text);
    std::istringstream in(text);
    const auto log = read_forcelog(in, "t.csv");
    CHECK(log.t_s.back() == (log.rows() == 3 ? 0.04 : 0.02));
    CHECK(log.Fn_N.front() == 1.5);
  }
  std::istringstream crlf(log_head + "t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase\r\n0,1.5,2,3,4,work\r\n0.02,1,2,3,4,tare");
  const auto log = read_forcelog(crlf, "t.csv");
  CHECK(log.phase == std::vector<Phase>{Phase::work, Phase::tare});
  CHECK(log.columns.back() == "phase");
  // A lone '\r' inside a line is not a line end: the old error, at the same place.
  check_against_reference(log_head + "t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase\n0,1,2,3,4,work\r\r\n");
  check_against_reference(log_head + "t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase\n0,1,2,3,4,work\n\n0.1,1,2,3,4,work\n");
}

TEST_CASE("values split across the 256 KiB chunks of a stream, and lines longer than a chunk", "[forcelog]") {
  std::string text = log_head + "t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase,comment\n";
  const std::string big(700000, 'x');  // one field longer than two chunks
  for (int i = 0; i < 30000; ++i) {
    text += std::to_string(i) + ".25,1.0625,-2.5e-3,3.125,400.5,work," + (i == 20000 ? big : "c" + std::to_string(i)) +
            "\n";
  }
  // The rows are 40-odd bytes: thousands of them straddle a chunk boundary somewhere in a number.
  REQUIRE(text.size() > 4 * (std::size_t{1} << 18));
  check_against_reference(text);
  std::istringstream in(text);
  const auto log = read_forcelog(in, "t.csv");
  REQUIRE(log.rows() == 30000);
  for (std::size_t i = 0; i < log.rows(); ++i) {
    REQUIRE(log.t_s[i] == static_cast<double>(i) + 0.25);
    REQUIRE(log.Ft_N[i] == -2.5e-3);
  }
  CHECK(log.extra[0].second[20000] == big);
  CHECK(log.extra[0].second[20001] == "c20001");
  // An error after the long line still names the right line.
  const std::size_t rows_line = 5;
  std::string broken = text;
  broken.replace(broken.find("\n25000.25,1.0625") + 10, 1, "x");
  check_against_reference(broken);
  std::istringstream bad(broken);
  CHECK_THROWS_WITH(read_forcelog(bad, "t.csv"),
                    Catch::StartsWith("t.csv:" + std::to_string(rows_line + 25000) + ": 'Fn_N'"));
}

TEST_CASE("a log big enough for the reserved, prefaulted columns reads as the old reader read it", "[forcelog]") {
  // 250,000 rows: above the reader's threshold for faulting the columns in on a second thread.
  std::string text = log_head + "t_s,Fn_N,Ft_N,delta_mm,n_rpm,phase,setpoint_rpm,rep,drive_freq_hz,comment\n";
  std::mt19937_64 random(21);
  for (int i = 0; i < 250000; ++i) {
    text += std::to_string(i) + ".5," + random_number(random) + ",3.25,2.9973," + random_number(random) + "," +
            (i % 2 == 0 ? "work" : "tare") + ",20," + std::to_string(1 + i / 10000) + ",3.33," +
            (i % 1000 == 0 ? "a longer comment than the first row's" : "") + "\n";
  }
  check_against_reference(text);
  // An error near the end, thrown while the second thread may still be at work.
  std::string broken = text;
  broken.replace(broken.find("\n249990.5,") + 1, 8, "249980.5");
  check_against_reference(broken);
  check_against_reference(broken, {.skip_bad_rows = true});
}
