#include "forcelog/read.hpp"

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
#include "forcelog/detail/line_reader.hpp"
#include "forcelog/detail/memory.hpp"
#include "forcelog/detail/numbers.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::forcelog {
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
    prefault_.stop();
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
        log_.extra.emplace_back(name, TextColumn{});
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
    numbers_.resize(columns_.size());
    sinks_.assign(columns_.size(), nullptr);
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      switch (columns_[c].kind) {
        case Kind::t_s:
          sinks_[c] = &log_.t_s;
          break;
        case Kind::Fn_N:
          sinks_[c] = &log_.Fn_N;
          break;
        case Kind::Ft_N:
          sinks_[c] = &log_.Ft_N;
          break;
        case Kind::delta_mm:
          sinks_[c] = &log_.delta_mm;
          break;
        case Kind::n_rpm:
          sinks_[c] = &log_.n_rpm;
          break;
        case Kind::setpoint_rpm:
          sinks_[c] = &log_.setpoint_rpm;
          break;
        default:
          break;
      }
    }
  }

  void data_rows(detail::LineReader& lines) {
    std::string_view line;
    std::size_t first_blank = 0;
    for (;;) {
      // The usual row: straight out of the reader's buffer, line end and all.
      if (reserved_ && first_blank == 0) {
        const auto rest = lines.buffered();
        if (const char* after = fast_row<true>(rest.data(), rest.data() + rest.size())) {
          lines.skip_line(static_cast<std::size_t>(after - rest.data()));
          last_row_line_ = lines.line_number();
          continue;
        }
      }
      if (!lines.next(line)) {
        break;
      }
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
      if (!fast_row(line)) {
        row_or_skip([&] { row(line, number); });
      } else {
        last_row_line_ = number;
      }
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
    // Each column is written once, front to back, right after this: on huge pages that costs one
    // page fault per 2 MiB instead of one per 4 KiB (a third of the reader's time on a 10-million-
    // row log went to page faults).
    const auto reserve = [this, rows](auto& v) {
      v.reserve(rows);
      detail::advise_huge_pages(v.data(), v.capacity() * sizeof(v[0]));
      prefault_.add(v.data(), v.capacity() * sizeof(v[0]));
    };
    for (auto* v : {&log_.t_s, &log_.Fn_N, &log_.Ft_N, &log_.delta_mm, &log_.n_rpm}) {
      reserve(*v);
    }
    reserve(log_.phase);
    for (const auto& c : columns_) {
      if (c.kind == Kind::setpoint_rpm) {
        reserve(log_.setpoint_rpm);
      }
      if (c.kind == Kind::rep) {
        reserve(log_.rep);
      }
      if (c.kind == Kind::numeric_text || c.kind == Kind::text) {
        // The text's bytes: the first row's field and a few bytes more per row, never more than
        // the rest of the file holds; a column of longer fields grows by doubling.
        auto& text = log_.extra[c.extra_index].second;
        const std::uint64_t bytes = std::min<std::uint64_t>(
            static_cast<std::uint64_t>(rows) * (fields_[&c - columns_.data()].size() + 4), size_hint_bytes_ - consumed);
        reserve(text.ends_buffer());
        text.bytes_buffer().reserve(static_cast<std::size_t>(bytes));
        detail::advise_huge_pages(text.bytes_buffer().data(), text.bytes_buffer().capacity());
        // The reservation may be well above what the column needs: fault in what the first row's
        // field length (and a byte) in every row would need.
        prefault_.add(
            text.bytes_buffer().data(),
            std::min<std::size_t>(rows * (fields_[&c - columns_.data()].size() + 1), text.bytes_buffer().capacity()));
      }
    }
    if (rows >= prefault_min_rows) {
      prefault_.start();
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

  // The fast path for a well-formed row: fields are found and converted in one pass over the
  // line, with no blanks around them, and appended to the columns. Anything it does not take
  // as it stands (blanks, an empty or malformed number, an unknown phase, a wrong field count,
  // time that does not increase, a number outside the fast grammar that std::from_chars also
  // refuses) is given up on, what was appended for the row is taken back (rollback), and row()
  // reads the line again: it accepts the row or throws the error it always threw, at the same
  // line and column.
  bool fast_row(std::string_view line) { return fast_row<false>(line.data(), line.data() + line.size()) != nullptr; }

  // With Raw = false, [p, end) is one line without its line end, and the row must fill it. With
  // Raw = true, [p, end) is what the input holds from the start of a line on, and the row must
  // end in '\n' or "\r\n" before `end` (LineReader's line ends); nothing runs past a '\n', so a
  // line is never searched for twice. Returns where the row ended (past its '\n' when Raw), or
  // nullptr, with what it appended for the row taken back, for what row() has to judge.
  template <bool Raw>
  const char* fast_row(const char* p, const char* const end) {
    const std::size_t n = columns_.size();
    for (std::size_t c = 0; c < n; ++c) {
      const bool last = c + 1 == n;
      const char* field_end = nullptr;
      switch (columns_[c].kind) {
        case Kind::t_s:
        case Kind::Fn_N:
        case Kind::Ft_N:
        case Kind::delta_mm:
        case Kind::n_rpm:
        case Kind::setpoint_rpm:
        case Kind::numeric_text:
          field_end = detail::scan_number(p, end, numbers_[c]);
          if (field_end == nullptr) {
            return rollback(c);
          }
          break;
        case Kind::phase: {
          if (end - p < 4) {
            return rollback(c);
          }
          const auto phase = phase_from_string(std::string_view(p, 4));
          if (!phase) {
            return rollback(c);
          }
          phase_ = *phase;
          field_end = p + 4;
          break;
        }
        case Kind::rep: {
          std::int32_t rep = 0;
          const char* q = p;
          while (q != end && q - p < 9 && static_cast<unsigned>(*q - '0') < 10) {
            rep = rep * 10 + (*q - '0');
            ++q;
          }
          if (rep < 1) {  // also no digits at all
            return rollback(c);
          }
          rep_ = rep;
          field_end = q;
          break;
        }
        case Kind::text: {
          std::string_view text;
          if constexpr (Raw) {
            const char* q = p;
            while (q != end && *q != ',' && *q != '\n') {
              ++q;
            }
            field_end = q;
            text = std::string_view(p, static_cast<std::size_t>(q - p));
            if (q != end && *q == '\n' && !text.empty() && text.back() == '\r') {
              text.remove_suffix(1);  // the '\r' of "\r\n", as LineReader drops it
            }
          } else {
            const auto* comma = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
            field_end = comma != nullptr ? comma : end;
            text = std::string_view(p, static_cast<std::size_t>(field_end - p));
          }
          if (!text.empty() &&
              (text.front() == ' ' || text.front() == '\t' || text.back() == ' ' || text.back() == '\t')) {
            text = trim(text);
          }
          fields_[c] = text;
          break;
        }
      }
      if (columns_[c].kind == Kind::numeric_text) {
        fields_[c] = std::string_view(p, static_cast<std::size_t>(field_end - p));
      }
      if (last) {
        if constexpr (Raw) {
          if (field_end != end && *field_end == '\r') {
            ++field_end;
          }
          if (field_end == end || *field_end != '\n') {
            return rollback(c);
          }
        } else if (field_end != end) {
          return rollback(c);
        }
      } else if (field_end == end || *field_end != ',') {
        return rollback(c);
      }
      switch (columns_[c].kind) {
        case Kind::t_s:
          if (!log_.t_s.empty() && !(numbers_[c] > log_.t_s.back())) {
            return rollback(c);
          }
          [[fallthrough]];
        case Kind::Fn_N:
        case Kind::Ft_N:
        case Kind::delta_mm:
        case Kind::n_rpm:
        case Kind::setpoint_rpm:
          sinks_[c]->push_back(numbers_[c]);
          break;
        case Kind::phase:
          log_.phase.push_back(phase_);
          break;
        case Kind::rep:
          log_.rep.push_back(rep_);
          break;
        case Kind::numeric_text:
        case Kind::text:
          log_.extra[columns_[c].extra_index].second.push_back(fields_[c]);
          break;
      }
      if (!last || Raw) {
        p = field_end + 1;
      }
    }
    return Raw ? p : end;
  }

  // Takes back what fast_row appended for columns [0, c) of a row it then gave up on.
  const char* rollback(std::size_t c) {
    for (std::size_t k = 0; k < c; ++k) {
      switch (columns_[k].kind) {
        case Kind::t_s:
        case Kind::Fn_N:
        case Kind::Ft_N:
        case Kind::delta_mm:
        case Kind::n_rpm:
        case Kind::setpoint_rpm:
          sinks_[k]->pop_back();
          break;
        case Kind::phase:
          log_.phase.pop_back();
          break;
        case Kind::rep:
          log_.rep.pop_back();
          break;
        case Kind::numeric_text:
        case Kind::text:
          log_.extra[columns_[k].extra_index].second.pop_back();
          break;
      }
    }
    return nullptr;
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
  std::vector<double> numbers_;  // the fast path's number of each column of the row at hand
  Phase phase_ = Phase::idle;
  std::int32_t rep_ = 0;
  std::vector<std::vector<double>*> sinks_;  // the typed column each numeric column goes to
  std::uint64_t size_hint_bytes_ = 0;
  // Declared after log_, so destroyed (stopped) before log_'s buffers are freed.
  detail::Prefaulter prefault_;
  static constexpr std::size_t prefault_min_rows = 200000;
  bool reserved_ = false;
  std::size_t last_row_line_ = 0;
};

}  // namespace

ForceLog read_forcelog(const std::filesystem::path& file, const ReadOptions& options) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(file.c_str(), "rb"), &std::fclose);
  if (!in) {
    throw InputError({file.string(), 0, ""}, "cannot open: " + std::generic_category().message(errno));
  }
  // A regular file is mapped and read in place; anything that cannot be mapped (a pipe, an empty
  // file) is read in chunks.
  if (const auto mapped = detail::MappedFile::map(fileno(in.get()))) {
    detail::LineReader lines(mapped->text());
    return Parser(file.string(), options, mapped->text().size()).parse(lines);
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

}  // namespace rheo::forcelog
