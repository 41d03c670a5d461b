#include "forcelog/read.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/error.hpp"
#include "forcelog/columns.hpp"
#include "forcelog/detail/line_reader.hpp"
#include "forcelog/detail/memory.hpp"
#include "forcelog/detail/numbers.hpp"
#include "forcelog/detail/separators.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::forcelog {
namespace {

using detail::NumberStatus;

// What the reader does with each column of a data row.
enum class Kind : std::uint8_t {
  number,        // a typed column of doubles: t_s, Fn_N, Ft_N, delta_mm, n_rpm, setpoint_rpm
  numeric_text,  // drive_freq_hz, drive_current_a, temp_c, rh_pct: checked to be a number, kept as text
  phase,
  rep,
  text,  // any other column, kept as it stands
};

// The typed columns of doubles, in the order of RowBlock's spans.
enum class Channel : std::uint8_t { t_s, Fn_N, Ft_N, delta_mm, n_rpm, setpoint_rpm, none };
inline constexpr std::array<std::string_view, 6> channel_names{"t_s",      "Fn_N",  "Ft_N",
                                                               "delta_mm", "n_rpm", "setpoint_rpm"};

struct Column {
  std::string name;
  Kind kind = Kind::text;
  Channel channel = Channel::none;  // for Kind::number
  std::size_t extra_index = 0;      // into ForceLog::extra for numeric_text and text
  double* values = nullptr;         // for Kind::number: the block's array of this column
};

Column column_of(std::string name) {
  Column column{std::move(name)};
  for (std::size_t k = 0; k < channel_names.size(); ++k) {
    if (column.name == channel_names[k]) {
      column.kind = Kind::number;
      column.channel = static_cast<Channel>(k);
      return column;
    }
  }
  if (column.name == "phase") {
    column.kind = Kind::phase;
  } else if (column.name == "rep") {
    column.kind = Kind::rep;
  } else if (find_column_spec(column.name)) {
    column.kind = Kind::numeric_text;  // the spec's optional columns that have no typed member
  }
  return column;
}

// "work", "tare" or "idle" in the four bytes at p, compared as one word.
std::optional<Phase> phase_at(const char* p) {
  const auto word = [](const char* text) {
    std::uint32_t w = 0;
    std::memcpy(&w, text, 4);
    return w;
  };
  const std::uint32_t w = word(p);
  if (w == word("work")) {
    return Phase::work;
  }
  if (w == word("tare")) {
    return Phase::tare;
  }
  if (w == word("idle")) {
    return Phase::idle;
  }
  return std::nullopt;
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

// The rows read but not yet handed to the sink: every column's values for up to block_rows rows,
// in memory that is reused from block to block (so stays in the cache).
struct Block {
  static constexpr std::size_t block_rows = 2048;
  std::array<std::vector<double>, channel_names.size()> numbers;  // by Channel; sized when present
  std::vector<Phase> phase = std::vector<Phase>(block_rows);
  std::vector<std::int32_t> rep;
  std::vector<TextColumn> extra;  // by ForceLog::extra index
  std::size_t rows = 0;
};

class Parser {
 public:
  // size_hint_bytes: the size of the input when known (0 otherwise), for RowSink::expect_rows.
  Parser(std::string source, const ReadOptions& options, RowSink& sink, std::uint64_t size_hint_bytes = 0)
      : source_(std::move(source)), options_(options), sink_(sink), size_hint_bytes_(size_hint_bytes) {
    log_.source = source_;
  }

  // Reads the metadata and the header into the returned log, and hands the rows to the sink.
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
    sink_.begin(log_);
    if (!sink_.keeps_text()) {
      text_columns_.clear();  // still checked (fast_row, row) but not copied
    }
    data_rows(lines);
    flush();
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
      Column column = column_of(name);
      if (column.kind == Kind::numeric_text || column.kind == Kind::text) {
        column.extra_index = log_.extra.size();
        log_.extra.emplace_back(name, TextColumn{});
        block_.extra.emplace_back();
        text_columns_.push_back(columns_.size());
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
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      auto& column = columns_[c];
      if (column.kind == Kind::number) {
        auto& values = block_.numbers[static_cast<std::size_t>(column.channel)];
        values.resize(Block::block_rows);
        column.values = values.data();
        if (column.channel == Channel::t_s) {
          time_column_ = c;
        }
      } else if (column.kind == Kind::rep) {
        block_.rep.resize(Block::block_rows);
      }
    }
  }

  void data_rows(detail::LineReader& lines) {
    std::string_view line;
    std::size_t first_blank = 0;
    for (;;) {
      // The usual row: straight out of the reader's buffer, line end and all.
      if (expected_ && first_blank == 0) {
        const auto rest = lines.buffered();
        if (const char* after = fast_row<true>(rest.data(), rest.data() + rest.size())) {
          lines.skip_line(static_cast<std::size_t>(after - rest.data()));
          commit_row(lines.line_number());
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
      if (fast_row<false>(line.data(), line.data() + line.size()) != nullptr) {
        commit_row(number);
      } else {
        row_or_skip([&] {
          row(line, number);
          commit_row(number);
        });
      }
      if (!expected_) {
        expect_rows(line, lines.bytes_consumed());
      }
    }
  }

  // The first row's length and the input's size give the row count closely enough for a sink to
  // allocate once.
  void expect_rows(std::string_view first_row, std::uint64_t consumed) {
    expected_ = true;
    if (size_hint_bytes_ <= consumed) {
      return;
    }
    const std::uint64_t bytes = size_hint_bytes_ - consumed;
    const std::uint64_t estimate = bytes / (first_row.size() + 1) * 11 / 10 + 16;
    sink_.expect_rows(static_cast<std::size_t>(std::min<std::uint64_t>(estimate, std::uint64_t{1} << 32)), bytes);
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
  // line, with no blanks around them, into the block's next row. Anything it does not take as it
  // stands (blanks, an empty or malformed number, an unknown phase, a wrong field count, time that
  // does not increase, a number outside the fast grammar that std::from_chars also refuses) it
  // gives up on, leaving the row uncommitted, and row() reads the line again: it accepts the row
  // or throws the error it always threw, at the same line and column.
  //
  // With Raw = false, [p, end) is one line without its line end, and the row must fill it. With
  // Raw = true, [p, end) is what the input holds from the start of a line on, and the row must
  // end in '\n' or "\r\n" before `end` (LineReader's line ends); nothing runs past a '\n', so a
  // line is never searched for twice. Returns where the row ended (past its '\n' when Raw), or
  // nullptr for what row() has to judge.
  template <bool Raw>
  const char* fast_row(const char* p, const char* const end) {
    if constexpr (Raw) {
      if (end - p >= 64) {
        const auto separators = detail::separators64(p);
        if (separators.newlines != 0) {
          return indexed_row(p, end, separators);
        }
      }
    }
    const std::size_t row = block_.rows;
    const std::size_t n = columns_.size();
    for (std::size_t c = 0; c < n; ++c) {
      const char* field_end =
          columns_[c].kind == Kind::text ? text_field<Raw>(p, end, fields_[c]) : typed_field(c, p, end, row);
      if (field_end == nullptr) {
        return nullptr;
      }
      if (c + 1 < n) {
        if (field_end == end || *field_end != ',') {
          return nullptr;
        }
        p = field_end + 1;
      } else if constexpr (Raw) {
        if (field_end != end && *field_end == '\r') {
          ++field_end;
        }
        if (field_end == end || *field_end != '\n') {
          return nullptr;
        }
        p = field_end + 1;
      } else if (field_end != end) {
        return nullptr;
      }
    }
    if (rows_ > 0 && !(columns_[time_column_].values[row] > last_t_s_)) {
      return nullptr;
    }
    return Raw ? p : end;
  }

  // fast_row for a row that ends within the 64 bytes at `line` (its line end is among
  // `separators.newlines`), [line, end) being the input from there on: each field's bounds come
  // from the separator masks, so no field waits for the one before it to be parsed, and each field
  // is then read as fast_row reads it and must end exactly at its bound. It takes and refuses the
  // same rows as fast_row's field-by-field path: tests/forcelog/test_fast_read.cpp holds both, on
  // short rows and long ones, mutated at random, to the errors and values of the old reader.
  const char* indexed_row(const char* const line, const char* const end, const detail::Separators& separators) {
    const std::size_t row = block_.rows;
    const std::size_t n = columns_.size();
    const auto newline = static_cast<unsigned>(std::countr_zero(separators.newlines));
    std::uint64_t commas = separators.commas & ((std::uint64_t{1} << newline) - 1);
    const char* const row_end = line + newline;  // the '\n'
    const char* const last_end = newline > 0 && row_end[-1] == '\r' ? row_end - 1 : row_end;
    const char* p = line;
    for (std::size_t c = 0; c < n; ++c) {
      // A wrong field count (too few commas here, too many after the loop) is row()'s to name.
      if (c + 1 < n && commas == 0) {
        return nullptr;
      }
      const char* field_end = last_end;
      if (c + 1 < n) {
        field_end = line + std::countr_zero(commas);
        commas &= commas - 1;
      }
      const Column& column = columns_[c];
      if (column.kind == Kind::number) {
        if (!detail::scan_field_number(p, field_end, end, column.values[row])) {
          return nullptr;
        }
      } else if (column.kind == Kind::text) {
        fields_[c] = without_blanks(std::string_view(p, static_cast<std::size_t>(field_end - p)));
      } else if (column.kind == Kind::numeric_text) {
        double unused = 0;
        if (!detail::scan_field_number(p, field_end, end, unused)) {
          return nullptr;
        }
        fields_[c] = std::string_view(p, static_cast<std::size_t>(field_end - p));
      } else if (column.kind == Kind::rep && field_end - p <= 8 && end - p >= 8) {
        std::uint64_t rep = 0;
        if (!detail::scan_field_digits(p, field_end, rep) || rep < 1) {
          return nullptr;
        }
        block_.rep[row] = static_cast<std::int32_t>(rep);
      } else if (typed_field(c, p, end, row) != field_end) {
        return nullptr;
      }
      p = field_end + 1;
    }
    if (commas != 0 || (rows_ > 0 && !(columns_[time_column_].values[row] > last_t_s_))) {
      return nullptr;
    }
    return row_end + 1;
  }

  // Field c of the block's next row, starting at p in [p, end), when its column is not text: read
  // and stored, and where it ends returned (nullptr for what row() has to judge). Both fast paths
  // read their fields with it; fast_row's field-by-field path then wants a separator there,
  // indexed_row the bound its masks gave.
  [[gnu::always_inline]] const char* typed_field(std::size_t c, const char* p, const char* const end, std::size_t row) {
    const Column& column = columns_[c];
    switch (column.kind) {
      case Kind::number:
        return detail::scan_number(p, end, column.values[row]);
      case Kind::numeric_text: {
        double unused = 0;
        const char* const field_end = detail::scan_number(p, end, unused);
        if (field_end != nullptr) fields_[c] = std::string_view(p, static_cast<std::size_t>(field_end - p));
        return field_end;
      }
      case Kind::phase: {
        const auto phase = end - p >= 4 ? phase_at(p) : std::nullopt;
        if (!phase) return nullptr;
        block_.phase[row] = *phase;
        return p + 4;
      }
      case Kind::rep: {
        std::uint64_t rep = 0;
        const char* const field_end = detail::read_digits(p, end, rep);
        if (field_end - p > 9 || rep < 1) return nullptr;  // also no digits at all
        block_.rep[row] = static_cast<std::int32_t>(rep);
        return field_end;
      }
      case Kind::text:
        break;
    }
    return nullptr;
  }

  // A text field as split() leaves it: blanks around it trimmed (the test first, since few have any).
  static std::string_view without_blanks(std::string_view text) {
    if (!text.empty() && (text.front() == ' ' || text.front() == '\t' || text.back() == ' ' || text.back() == '\t')) {
      return trim(text);
    }
    return text;
  }

  // A text field at p: up to the next ',' (or, when Raw, line end), trimmed as split() trims.
  template <bool Raw>
  static const char* text_field(const char* p, const char* const end, std::string_view& text) {
    const char* field_end = nullptr;
    if constexpr (Raw) {
      field_end = p;
      while (field_end != end && *field_end != ',' && *field_end != '\n') {
        ++field_end;
      }
      text = std::string_view(p, static_cast<std::size_t>(field_end - p));
      if (field_end != end && *field_end == '\n' && !text.empty() && text.back() == '\r') {
        text.remove_suffix(1);  // the '\r' of "\r\n", as LineReader drops it
      }
    } else {
      const auto* comma = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
      field_end = comma != nullptr ? comma : end;
      text = std::string_view(p, static_cast<std::size_t>(field_end - p));
    }
    text = without_blanks(text);
    return field_end;
  }

  // Makes the block's next row, filled by fast_row or row(), part of the log: its text fields
  // are copied out of the input (before the input's buffer moves on), and a full block goes to
  // the sink.
  void commit_row(std::size_t line_number) {
    for (const std::size_t c : text_columns_) {
      block_.extra[columns_[c].extra_index].push_back(fields_[c]);
    }
    last_t_s_ = columns_[time_column_].values[block_.rows];
    last_row_line_ = line_number;
    ++rows_;
    if (++block_.rows == Block::block_rows) {
      flush();
    }
  }

  void flush() {
    if (block_.rows == 0) {
      return;
    }
    const std::size_t rows = block_.rows;
    const auto numbers = [&](Channel channel) {
      const auto& values = block_.numbers[static_cast<std::size_t>(channel)];
      return std::span<const double>(values.data(), values.empty() ? 0 : rows);
    };
    RowBlock block;
    block.first_row = rows_ - rows;
    block.rows = rows;
    block.t_s = numbers(Channel::t_s);
    block.Fn_N = numbers(Channel::Fn_N);
    block.Ft_N = numbers(Channel::Ft_N);
    block.delta_mm = numbers(Channel::delta_mm);
    block.n_rpm = numbers(Channel::n_rpm);
    block.setpoint_rpm = numbers(Channel::setpoint_rpm);
    block.phase = std::span<const Phase>(block_.phase.data(), rows);
    block.rep = std::span<const std::int32_t>(block_.rep.data(), block_.rep.empty() ? 0 : rows);
    block.extra = block_.extra;
    sink_.rows(block);
    block_.rows = 0;
    for (auto& text : block_.extra) {
      text.clear();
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

  // The checking path: the row's fields split and trimmed, each converted with the exact message
  // on failure, into the block's next row (committed by the caller).
  void row(std::string_view line, std::size_t line_number) {
    split(line, line_number);
    const std::size_t slot = block_.rows;
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      switch (columns_[c].kind) {
        case Kind::number:
          columns_[c].values[slot] = number(c, line_number);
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
          block_.phase[slot] = *p;
          break;
        }
        case Kind::rep: {
          const auto f = fields_[c];
          std::int32_t rep = 0;
          const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), rep);
          if (ec != std::errc() || ptr != f.data() + f.size() || rep < 1) {
            fail(line_number, "rep", "expected a repetition index (a whole number >= 1), got '" + std::string(f) + "'");
          }
          block_.rep[slot] = rep;
          break;
        }
      }
    }
    if (rows_ > 0 && !(columns_[time_column_].values[slot] > last_t_s_)) {
      fail(line_number, "t_s",
           "expected a time greater than the previous row's " + detail::shortest(last_t_s_) + " s (line " +
               std::to_string(last_row_line_) + "), got '" + std::string(fields_[time_column_]) + "'");
    }
  }

  std::string source_;
  ReadOptions options_;
  RowSink& sink_;
  ForceLog log_;  // metadata, columns and the skip report; the rows go to sink_
  std::map<std::string, std::size_t, std::less<>> key_lines_;
  std::vector<Column> columns_;
  std::vector<std::size_t> text_columns_;  // the columns kept as text, in file order
  std::size_t time_column_ = 0;
  std::vector<std::string_view> fields_;  // the text of each field of the row at hand
  Block block_;
  std::uint64_t size_hint_bytes_ = 0;
  bool expected_ = false;
  std::size_t rows_ = 0;  // rows committed so far
  double last_t_s_ = 0;   // the time of the last committed row
  std::size_t last_row_line_ = 0;
};

// The sink of read_forcelog: every block appended to one ForceLog.
class WholeLog final : public RowSink {
 public:
  void begin(const ForceLog& header) override { log_ = header; }

  // Growing ten-million-entry vectors by doubling copies each of them several times: the columns
  // are allocated once for the estimated rows. Each is written once, front to back, right after
  // this: on huge pages that costs one page fault per 2 MiB instead of one per 4 KiB (a third of
  // the reader's time on a 10-million-row log went to page faults), and a second thread faults
  // them in ahead of the parser.
  void expect_rows(std::size_t rows, std::uint64_t bytes) override {
    expected_rows_ = rows;
    expected_bytes_ = bytes;
    for (auto* v : {&log_.t_s, &log_.Fn_N, &log_.Ft_N, &log_.delta_mm, &log_.n_rpm}) {
      reserve(*v, rows);
    }
    reserve(log_.phase, rows);
    for (const auto& name : log_.columns) {
      if (name == "setpoint_rpm") {
        reserve(log_.setpoint_rpm, rows);
      } else if (name == "rep") {
        reserve(log_.rep, rows);
      }
    }
    for (auto& [name, text] : log_.extra) {
      reserve(text.ends_buffer(), rows);
    }
  }

  void rows(const RowBlock& block) override {
    if (block.first_row == 0 && expected_rows_ > 0) {
      reserve_text(block);
    }
    append(log_.t_s, block.t_s);
    append(log_.Fn_N, block.Fn_N);
    append(log_.Ft_N, block.Ft_N);
    append(log_.delta_mm, block.delta_mm);
    append(log_.n_rpm, block.n_rpm);
    append(log_.phase, block.phase);
    append(log_.setpoint_rpm, block.setpoint_rpm);
    append(log_.rep, block.rep);
    for (std::size_t i = 0; i < block.extra.size(); ++i) {
      log_.extra[i].second.append(block.extra[i]);
    }
  }

  // The log, with the skip report of `header` (what the parser returned).
  ForceLog finish(ForceLog header) {
    prefault_.stop();
    log_.skipped_rows = header.skipped_rows;
    log_.skipped_reasons = std::move(header.skipped_reasons);
    return std::move(log_);
  }

 private:
  template <typename T>
  void reserve(std::vector<T>& v, std::size_t rows) {
    v.reserve(rows);
    detail::advise_huge_pages(v.data(), v.capacity() * sizeof(T));
    prefault_.add(v.data(), v.capacity() * sizeof(T));
  }

  // The text's bytes: the first block's mean field length and a few bytes more per row, never more
  // than the rest of the input holds; a column of longer fields grows by doubling.
  void reserve_text(const RowBlock& first) {
    for (std::size_t i = 0; i < first.extra.size(); ++i) {
      auto& bytes = log_.extra[i].second.bytes_buffer();
      const std::uint64_t per_row = first.extra[i].bytes().size() / first.rows;
      bytes.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(expected_rows_ * (per_row + 4), expected_bytes_)));
      detail::advise_huge_pages(bytes.data(), bytes.capacity());
      // The reservation may be well above what the column needs: fault in what the mean field
      // length (and a byte) in every row would need.
      prefault_.add(bytes.data(), std::min<std::size_t>(expected_rows_ * (per_row + 1), bytes.capacity()));
    }
    if (expected_rows_ >= prefault_min_rows) {
      prefault_.start();
    }
  }

  template <typename T>
  static void append(std::vector<T>& to, std::span<const T> from) {
    to.insert(to.end(), from.begin(), from.end());
  }

  ForceLog log_;
  std::size_t expected_rows_ = 0;
  std::uint64_t expected_bytes_ = 0;
  // Declared after log_, so destroyed (stopped) before log_'s buffers are freed.
  detail::Prefaulter prefault_;
  static constexpr std::size_t prefault_min_rows = 200000;
};

// Reads `file`, mapped where it can be (a regular file), else in chunks.
ForceLog parse_file(const std::filesystem::path& file, RowSink& sink, const ReadOptions& options) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(file.c_str(), "rb"), &std::fclose);
  if (!in) {
    throw InputError({file.string(), 0, ""}, "cannot open: " + std::generic_category().message(errno));
  }
  // A regular file is mapped and read in place; anything that cannot be mapped (a pipe, an empty
  // file) is read in chunks.
  if (const auto mapped = detail::MappedFile::map(fileno(in.get()))) {
    detail::LineReader lines(mapped->text());
    return Parser(file.string(), options, sink, mapped->text().size()).parse(lines);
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
  return Parser(file.string(), options, sink, size_error ? 0 : size).parse(lines);
}

ForceLog parse_stream(std::istream& in, const std::string& source_name, RowSink& sink, const ReadOptions& options) {
  detail::LineReader lines([&](char* buffer, std::size_t size) {
    const auto got = in.rdbuf()->sgetn(buffer, static_cast<std::streamsize>(size));
    return got > 0 ? static_cast<std::size_t>(got) : std::size_t{0};
  });
  return Parser(source_name, options, sink).parse(lines);
}

}  // namespace

ForceLog read_forcelog(const std::filesystem::path& file, const ReadOptions& options) {
  WholeLog whole;
  return whole.finish(parse_file(file, whole, options));
}

ForceLog read_forcelog(std::istream& in, const std::string& source_name, const ReadOptions& options) {
  WholeLog whole;
  return whole.finish(parse_stream(in, source_name, whole, options));
}

ForceLog read_forcelog_rows(const std::filesystem::path& file, RowSink& sink, const ReadOptions& options) {
  return parse_file(file, sink, options);
}

ForceLog read_forcelog_rows(std::istream& in, const std::string& source_name, RowSink& sink,
                            const ReadOptions& options) {
  return parse_stream(in, source_name, sink, options);
}

}  // namespace rheo::forcelog
