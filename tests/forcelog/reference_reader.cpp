// The force-log reader as it was before the fast reader (commit bcdeff3, forcelog/read.cpp and
// forcelog/detail/line_reader.hpp), kept verbatim apart from its namespace so that tests can
// check that the fast reader returns exactly what it returned: the same values bit for bit,
// the same errors at the same line and column. Not part of any library; tests only.
#include "reference_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/error.hpp"
#include "forcelog/columns.hpp"
#include "forcelog/detail/numbers.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::forcelog::reference {
namespace detail {
using namespace rheo::forcelog::detail;
class LineReader {
 public:
  // fill(buffer, size) puts up to size bytes into buffer and returns how many; 0 = end of input.
  using Fill = std::function<std::size_t(char*, std::size_t)>;
  explicit LineReader(Fill fill, std::size_t chunk_bytes = std::size_t{1} << 18)
      : fill_(std::move(fill)), buffer_(std::make_unique_for_overwrite<char[]>(chunk_bytes)), capacity_(chunk_bytes) {}

  // The next line without its '\n' (nor a '\r' before it); false at the end of the input. The view
  // is valid until the next call.
  bool next(std::string_view& line) {
    for (;;) {
      const char* begin = buffer_.get() + pos_;
      const auto* newline = static_cast<const char*>(std::memchr(begin, '\n', end_ - pos_));
      if (newline != nullptr) {
        const auto length = static_cast<std::size_t>(newline - begin);
        pos_ += length + 1;
        consumed_ += length + 1;
        line = without_cr(begin, length);
        ++number_;
        return true;
      }
      if (eof_) {
        if (pos_ == end_) {
          return false;
        }
        const std::size_t length = end_ - pos_;
        pos_ = end_;
        consumed_ += length;
        line = without_cr(begin, length);
        ++number_;
        return true;
      }
      const std::size_t rest = end_ - pos_;
      if (pos_ > 0) {
        std::memmove(buffer_.get(), begin, rest);
        pos_ = 0;
        end_ = rest;
      }
      if (end_ == capacity_) {  // a line longer than a chunk
        auto bigger = std::make_unique_for_overwrite<char[]>(capacity_ * 2);
        std::memcpy(bigger.get(), buffer_.get(), end_);
        buffer_ = std::move(bigger);
        capacity_ *= 2;
      }
      const std::size_t got = fill_(buffer_.get() + end_, capacity_ - end_);
      if (got == 0) {
        eof_ = true;
      }
      end_ += got;
    }
  }

  // 1-based number of the line last returned (0 before the first).
  std::size_t line_number() const { return number_; }
  // Bytes of input handed out so far, line ends included.
  std::uint64_t bytes_consumed() const { return consumed_; }

 private:
  static std::string_view without_cr(const char* begin, std::size_t length) {
    if (length > 0 && begin[length - 1] == '\r') {
      --length;
    }
    return {begin, length};
  }

  Fill fill_;
  std::unique_ptr<char[]> buffer_;  // not zero-filled: every byte read is written by fill_ first
  std::size_t capacity_ = 0;
  std::size_t pos_ = 0;
  std::size_t end_ = 0;
  std::size_t number_ = 0;
  std::uint64_t consumed_ = 0;
  bool eof_ = false;
};

}  // namespace detail
namespace {

using detail::NumberStatus;

// What the reader does with each column of a data row.
enum class Kind : std::uint8_t { t_s, Fn_N, Ft_N, delta_mm, n_rpm, phase, setpoint_rpm, rep, numeric_text, text };

struct Column {
  std::string name;
  Kind kind = Kind::text;
  std::size_t extra_index = 0;  // into ForceLog::extra for numeric_text and text
};

Kind kind_of(std::string_view name) {
  if (name == "t_s") {
    return Kind::t_s;
  }
  if (name == "Fn_N") {
    return Kind::Fn_N;
  }
  if (name == "Ft_N") {
    return Kind::Ft_N;
  }
  if (name == "delta_mm") {
    return Kind::delta_mm;
  }
  if (name == "n_rpm") {
    return Kind::n_rpm;
  }
  if (name == "phase") {
    return Kind::phase;
  }
  if (name == "setpoint_rpm") {
    return Kind::setpoint_rpm;
  }
  if (name == "rep") {
    return Kind::rep;
  }
  if (find_column_spec(name)) {
    return Kind::numeric_text;  // drive_freq_hz, drive_current_a, temp_c, rh_pct
  }
  return Kind::text;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) {
    s.remove_suffix(1);
  }
  return s;
}

bool is_key(std::string_view key) {
  if (key.empty() || key.front() < 'a' || key.front() > 'z') {
    return false;
  }
  for (char c : key) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) {
      return false;
    }
  }
  return true;
}

bool is_profile_id(std::string_view id) {
  if (id.empty() || id.front() == '.') {
    return false;
  }
  for (char c : id) {
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' ||
          c == '.')) {
      return false;
    }
  }
  return true;
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    out += (out.empty() ? "" : ",") + n;
  }
  return out;
}

std::string number_problem(NumberStatus status, std::string_view what, std::string_view text) {
  std::string expected = "expected " + std::string(what);
  switch (status) {
    case NumberStatus::ok:
      break;
    case NumberStatus::not_a_number:
      return expected + ", got '" + std::string(text) + "'";
    case NumberStatus::not_finite:
      return expected + ", got the non-finite value '" + std::string(text) + "'";
    case NumberStatus::out_of_range:
      return expected + ", got '" + std::string(text) + "', outside the range of a double";
  }
  return expected;
}

class Parser {
 public:
  // size_hint_bytes: the size of the input when known (0 otherwise), to reserve the columns once.
  Parser(std::string source, const ReadOptions& options, std::uint64_t size_hint_bytes = 0)
      : source_(std::move(source)), options_(options), size_hint_bytes_(size_hint_bytes) {
    log_.source = source_;
  }

  ForceLog parse(detail::LineReader& lines) {
    std::string_view line;
    bool have_header = false;
    while (lines.next(line)) {
      if (lines.line_number() == 1 && line.starts_with("\xEF\xBB\xBF")) {
        line.remove_prefix(3);  // UTF-8 BOM
      }
      if (line.starts_with("#")) {
        metadata_line(line, lines.line_number());
        continue;
      }
      header(line, lines.line_number());
      have_header = true;
      break;
    }
    if (!have_header) {
      fail(lines.line_number() == 0 ? 1 : lines.line_number(), "",
           lines.line_number() == 0
               ? "expected the metadata block and a header line, got an empty file"
               : "expected a header line (column names) after the metadata block, got end of file");
    }
    data_rows(lines);
    return std::move(log_);
  }

 private:
  [[noreturn]] void fail(std::size_t line, std::string field, const std::string& problem) const {
    throw InputError({source_, line, std::move(field)}, problem);
  }

  double required_number(std::string_view text, std::size_t line, const std::string& key, std::string_view what) {
    double value = 0;
    const auto status = detail::parse_double(text, value);
    if (status != NumberStatus::ok) {
      fail(line, key, number_problem(status, what, text));
    }
    return value;
  }

  void metadata_line(std::string_view line, std::size_t number) {
    if (!line.starts_with("# ")) {
      fail(number, "", "expected a metadata line '# key: value', got '" + std::string(line) + "'");
    }
    const auto body = line.substr(2);
    const auto colon = body.find(':');
    if (colon == std::string_view::npos) {
      fail(number, "", "expected a metadata line '# key: value', got '" + std::string(line) + "'");
    }
    const std::string key(trim(body.substr(0, colon)));
    const std::string value(trim(body.substr(colon + 1)));
    if (!is_key(key)) {
      fail(number, key, "expected a metadata key in lower case with underscores, got '" + key + "'");
    }
    if (auto it = key_lines_.find(key); it != key_lines_.end()) {
      fail(number, key, "key given twice (first at line " + std::to_string(it->second) + "); expected each key once");
    }
    key_lines_.emplace(key, number);
    check_known_key(key, value, number);
    log_.metadata.emplace_back(key, value);
  }

  void check_known_key(const std::string& key, const std::string& value, std::size_t number) {
    if (key == "format") {
      if (value != format_id) {
        fail(number, key, "expected '" + std::string(format_id) + "', got '" + value + "'");
      }
    } else if (key == "rig") {
      if (!is_profile_id(value)) {
        fail(number, key, "expected a rig profile id (a file name in hw-profiles/ without .toml), got '" + value + "'");
      }
      if (options_.check_rig && !profile::find_profile(value)) {
        std::string searched;
        for (const auto& dir : profile::profile_search_path()) {
          searched += (searched.empty() ? "" : ", ") + dir.string();
        }
        fail(number, key,
             "unknown rig '" + value + "': expected a profile " + value + ".toml in " +
                 (searched.empty() ? std::string("(no profile directory)") : searched));
      }
      log_.rig = value;
    } else if (key == "sample_rate_hz") {
      const double rate = required_number(value, number, key, "a positive sample rate in Hz");
      if (!(rate > 0)) {
        fail(number, key, "expected a positive sample rate in Hz, got '" + value + "'");
      }
      log_.sample_rate_hz = rate;
    } else if (key == "material") {
      log_.material = value;
    } else if (key == "moisture_pct") {
      const double m = required_number(value, number, key, "a moisture content in % w/w");
      if (m < 0 || m > 100) {
        fail(number, key, "expected a moisture content between 0 and 100 % w/w, got '" + value + "'");
      }
      log_.moisture_pct = m;
    } else if (key == "particle_d50_um" || key == "bed_mass_g") {
      const double v = required_number(value, number, key, "a positive number");
      if (!(v > 0)) {
        fail(number, key, "expected a positive number, got '" + value + "'");
      }
    } else if (key == "speed_source") {
      if (value != "setpoint" && value != "measured") {
        fail(number, key, "expected 'setpoint' or 'measured', got '" + value + "'");
      }
      log_.speed_is_measured = value == "measured";
    }
  }

  void header(std::string_view line, std::size_t number) {
    for (auto key : required_keys) {
      if (!key_lines_.contains(std::string(key))) {
        fail(number, std::string(key),
             "missing required metadata key; expected a line '# " + std::string(key) + ": ...' before the header");
      }
    }
    std::map<std::string, std::size_t, std::less<>> seen;
    std::size_t start = 0;
    for (;;) {
      const auto comma = line.find(',', start);
      const std::string name(
          trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
      if (name.empty()) {
        fail(number, "",
             "expected a column name at position " + std::to_string(columns_.size() + 1) + ", got an empty field");
      }
      if (seen.contains(name)) {
        fail(number, name, "column given twice; expected each column once");
      }
      seen.emplace(name, columns_.size());
      Column column{name, kind_of(name), 0};
      if (column.kind == Kind::numeric_text || column.kind == Kind::text) {
        column.extra_index = log_.extra.size();
        log_.extra.emplace_back(name, std::vector<std::string>{});
      }
      columns_.push_back(std::move(column));
      log_.columns.push_back(name);
      if (comma == std::string_view::npos) {
        break;
      }
      start = comma + 1;
    }
    for (const auto& spec : required_columns) {
      if (!seen.contains(spec.name)) {
        fail(number, std::string(spec.name),
             "missing required column (" + std::string(spec.meaning) + "); the header has " + join(log_.columns));
      }
    }
    fields_.resize(columns_.size());
  }

  void data_rows(detail::LineReader& lines) {
    std::string_view line;
    std::size_t first_blank = 0;
    while (lines.next(line)) {
      const std::size_t number = lines.line_number();
      if (trim(line).empty()) {
        if (first_blank == 0) {
          first_blank = number;
        }
        continue;
      }
      if (first_blank != 0) {
        // Blank lines at the very end are harmless; inside the data they are a row with no fields.
        row_or_skip([&] {
          fail(first_blank, columns_.front().name,
               "empty line inside the data; expected a row of " + std::to_string(columns_.size()) + " fields");
        });
        for (std::size_t extra = first_blank + 1; extra < number; ++extra) {
          row_or_skip([&] { fail(extra, columns_.front().name, "empty line inside the data"); });
        }
        first_blank = 0;
      }
      row_or_skip([&] { row(line, number); });
      if (!reserved_) {
        reserve_from(line, lines.bytes_consumed());
      }
    }
  }

  // Growing ten-million-entry vectors by doubling copies each of them several times; the first
  // row's length and the file size give the row count closely enough to allocate once.
  void reserve_from(std::string_view first_row, std::uint64_t consumed) {
    reserved_ = true;
    if (size_hint_bytes_ <= consumed) {
      return;
    }
    const std::uint64_t estimate = (size_hint_bytes_ - consumed) / (first_row.size() + 1) * 11 / 10 + 16;
    const auto rows = static_cast<std::size_t>(std::min<std::uint64_t>(estimate, std::uint64_t{1} << 32));
    for (auto* v : {&log_.t_s, &log_.Fn_N, &log_.Ft_N, &log_.delta_mm, &log_.n_rpm}) {
      v->reserve(rows);
    }
    log_.phase.reserve(rows);
    for (const auto& c : columns_) {
      if (c.kind == Kind::setpoint_rpm) {
        log_.setpoint_rpm.reserve(rows);
      }
      if (c.kind == Kind::rep) {
        log_.rep.reserve(rows);
      }
      if (c.kind == Kind::numeric_text || c.kind == Kind::text) {
        log_.extra[c.extra_index].second.reserve(rows);
      }
    }
  }

  template <typename Body>
  void row_or_skip(Body body) {
    if (!options_.skip_bad_rows) {
      return body();
    }
    try {
      body();
    } catch (const InputError& e) {
      ++log_.skipped_rows;
      if (log_.skipped_reasons.size() < options_.max_skip_messages) {
        log_.skipped_reasons.emplace_back(e.what());
      }
    }
  }

  void split(std::string_view line, std::size_t number) {
    const std::size_t n = columns_.size();
    const char* p = line.data();
    const char* const end = p + line.size();
    for (std::size_t c = 0; c < n; ++c) {
      const auto* comma = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
      if (c + 1 < n && comma == nullptr) {
        fail(number, columns_[c + 1].name,
             "expected " + std::to_string(n) + " fields (" + join(log_.columns) + "), got " + std::to_string(c + 1) +
                 ": no field for column '" + columns_[c + 1].name + "'");
      }
      if (c + 1 == n && comma != nullptr) {
        std::size_t count = n;
        for (const char* q = comma; q < end; ++q) {
          count += *q == ',';
        }
        fail(number, "field " + std::to_string(n + 1),
             "expected " + std::to_string(n) + " fields (" + join(log_.columns) + "), got " + std::to_string(count));
      }
      const char* field_end = comma ? comma : end;
      fields_[c] = trim(std::string_view(p, static_cast<std::size_t>(field_end - p)));
      p = field_end + 1;
    }
  }

  double number(std::size_t c, std::size_t line) const {
    double value = 0;
    const auto status = detail::parse_double(fields_[c], value);
    if (status != NumberStatus::ok) {
      const auto spec = find_column_spec(columns_[c].name);
      const std::string unit = spec && !spec->unit.empty() ? " in " + std::string(spec->unit) : "";
      fail(line, columns_[c].name, number_problem(status, "a finite number" + unit, fields_[c]));
    }
    return value;
  }

  void row(std::string_view line, std::size_t line_number) {
    split(line, line_number);
    double t = 0, Fn = 0, Ft = 0, delta = 0, n = 0, setpoint = 0;
    Phase phase = Phase::idle;
    std::int32_t rep = 0;
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      switch (columns_[c].kind) {
        case Kind::t_s:
          t = number(c, line_number);
          break;
        case Kind::Fn_N:
          Fn = number(c, line_number);
          break;
        case Kind::Ft_N:
          Ft = number(c, line_number);
          break;
        case Kind::delta_mm:
          delta = number(c, line_number);
          break;
        case Kind::n_rpm:
          n = number(c, line_number);
          break;
        case Kind::setpoint_rpm:
          setpoint = number(c, line_number);
          break;
        case Kind::numeric_text:
          (void)number(c, line_number);
          break;
        case Kind::text:
          break;
        case Kind::phase: {
          const auto p = phase_from_string(fields_[c]);
          if (!p) {
            fail(line_number, "phase", "expected 'work', 'tare' or 'idle', got '" + std::string(fields_[c]) + "'");
          }
          phase = *p;
          break;
        }
        case Kind::rep: {
          const auto f = fields_[c];
          const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), rep);
          if (ec != std::errc() || ptr != f.data() + f.size() || rep < 1) {
            fail(line_number, "rep", "expected a repetition index (a whole number >= 1), got '" + std::string(f) + "'");
          }
          break;
        }
      }
    }
    if (!log_.t_s.empty() && !(t > log_.t_s.back())) {
      fail(line_number, "t_s",
           "expected a time greater than the previous row's " + detail::shortest(log_.t_s.back()) + " s (line " +
               std::to_string(last_row_line_) + "), got '" + std::string(fields_[time_column()]) + "'");
    }
    log_.t_s.push_back(t);
    log_.Fn_N.push_back(Fn);
    log_.Ft_N.push_back(Ft);
    log_.delta_mm.push_back(delta);
    log_.n_rpm.push_back(n);
    log_.phase.push_back(phase);
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const auto& col = columns_[c];
      if (col.kind == Kind::setpoint_rpm) {
        log_.setpoint_rpm.push_back(setpoint);
      } else if (col.kind == Kind::rep) {
        log_.rep.push_back(rep);
      } else if (col.kind == Kind::numeric_text || col.kind == Kind::text) {
        log_.extra[col.extra_index].second.emplace_back(fields_[c]);
      }
    }
    last_row_line_ = line_number;
  }

  std::size_t time_column() const {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      if (columns_[c].kind == Kind::t_s) {
        return c;
      }
    }
    return 0;
  }

  std::string source_;
  ReadOptions options_;
  ForceLog log_;
  std::map<std::string, std::size_t, std::less<>> key_lines_;
  std::vector<Column> columns_;
  std::vector<std::string_view> fields_;
  std::uint64_t size_hint_bytes_ = 0;
  bool reserved_ = false;
  std::size_t last_row_line_ = 0;
};

}  // namespace

ForceLog read_forcelog(const std::filesystem::path& file, const ReadOptions& options) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(file.c_str(), "rb"), &std::fclose);
  if (!in) {
    throw InputError({file.string(), 0, ""}, "cannot open: " + std::generic_category().message(errno));
  }
  detail::LineReader lines([&](char* buffer, std::size_t size) {
    const std::size_t got = std::fread(buffer, 1, size, in.get());
    if (got < size && std::ferror(in.get())) {
      throw InputError({file.string(), 0, ""}, "read error");
    }
    return got;
  });
  std::error_code size_error;
  const auto size = std::filesystem::file_size(file, size_error);
  return Parser(file.string(), options, size_error ? 0 : size).parse(lines);
}

ForceLog read_forcelog(std::istream& in, const std::string& source_name, const ReadOptions& options) {
  detail::LineReader lines([&](char* buffer, std::size_t size) {
    const auto got = in.rdbuf()->sgetn(buffer, static_cast<std::streamsize>(size));
    return got > 0 ? static_cast<std::size_t>(got) : std::size_t{0};
  });
  return Parser(source_name, options).parse(lines);
}

}  // namespace rheo::forcelog::reference
