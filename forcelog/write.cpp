#include "forcelog/write.hpp"

#include <charconv>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "forcelog/columns.hpp"
#include "forcelog/detail/numbers.hpp"

namespace rheo::forcelog {
namespace {

[[noreturn]] void refuse(const std::string& problem) { throw std::invalid_argument("write_forcelog: " + problem); }

// A metadata value or a text field must read back as the same text: no line break, no comma in
// a field, no leading or trailing blank (the reader trims those).
void check_text(std::string_view text, const std::string& what, bool is_field) {
  if (text.find_first_of(is_field ? ",\n\r" : "\n\r") != std::string::npos) {
    refuse(what + " contains a " + (is_field ? "comma or " : "") + "line break: '" + std::string(text) + "'");
  }
  if (!text.empty() && (text.front() == ' ' || text.front() == '\t' || text.back() == ' ' || text.back() == '\t')) {
    refuse(what + " has leading or trailing blanks, which a reader would drop: '" + std::string(text) + "'");
  }
}

bool same_number(const std::string& text, double value) {
  double parsed = 0;
  return detail::parse_double(text, parsed) == detail::NumberStatus::ok && parsed == value;
}

std::vector<std::pair<std::string, std::string>> metadata_to_write(const ForceLog& log) {
  std::vector<std::pair<std::string, std::string>> typed;
  typed.emplace_back("format", std::string(format_id));
  typed.emplace_back("rig", log.rig);
  typed.emplace_back("sample_rate_hz", detail::shortest(log.sample_rate_hz));
  if (!log.material.empty()) {
    typed.emplace_back("material", log.material);
  }
  if (log.moisture_pct) {
    typed.emplace_back("moisture_pct", detail::shortest(*log.moisture_pct));
  }
  if (log.speed_is_measured) {
    typed.emplace_back("speed_source", "measured");
  }

  for (const auto& [key, value] : log.metadata) {
    const bool agrees = key == "format"           ? value == format_id
                        : key == "rig"            ? value == log.rig
                        : key == "sample_rate_hz" ? same_number(value, log.sample_rate_hz)
                        : key == "material"       ? value == log.material
                        : key == "moisture_pct"   ? log.moisture_pct && same_number(value, *log.moisture_pct)
                        : key == "speed_source"   ? value == (log.speed_is_measured ? "measured" : "setpoint")
                                                  : true;
    if (!agrees) {
      refuse("metadata '" + key + "' is '" + value + "', but the log's typed member says otherwise");
    }
  }
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& entry : typed) {
    bool listed = false;
    for (const auto& m : log.metadata) {
      listed = listed || m.first == entry.first;
    }
    if (!listed) {
      out.push_back(entry);
    }
  }
  // `format` first, wherever the metadata had it: readers look for it at the top.
  for (const auto& m : log.metadata) {
    if (m.first == "format") {
      out.insert(out.begin(), m);
    }
  }
  for (const auto& m : log.metadata) {
    if (m.first != "format") {
      out.push_back(m);
    }
  }
  return out;
}

enum class Source : std::uint8_t { numbers, phase, rep, text };

struct OutColumn {
  std::string name;
  Source source = Source::numbers;
  const std::vector<double>* numbers = nullptr;
  const TextColumn* text = nullptr;
};

std::vector<OutColumn> columns_to_write(const ForceLog& log) {
  std::vector<std::string> names = log.columns;
  if (names.empty()) {
    for (const auto& c : required_columns) {
      names.emplace_back(c.name);
    }
    if (!log.setpoint_rpm.empty()) {
      names.emplace_back("setpoint_rpm");
    }
    if (!log.rep.empty()) {
      names.emplace_back("rep");
    }
    for (const auto& [name, values] : log.extra) {
      names.push_back(name);
    }
  }
  std::vector<OutColumn> out;
  std::size_t extras_used = 0;
  bool setpoint_used = false, rep_used = false;
  for (const auto& name : names) {
    OutColumn c{name};
    if (name == "t_s") {
      c.numbers = &log.t_s;
    } else if (name == "Fn_N") {
      c.numbers = &log.Fn_N;
    } else if (name == "Ft_N") {
      c.numbers = &log.Ft_N;
    } else if (name == "delta_mm") {
      c.numbers = &log.delta_mm;
    } else if (name == "n_rpm") {
      c.numbers = &log.n_rpm;
    } else if (name == "setpoint_rpm") {
      c.numbers = &log.setpoint_rpm, setpoint_used = true;
    } else if (name == "phase") {
      c.source = Source::phase;
    } else if (name == "rep") {
      c.source = Source::rep, rep_used = true;
    } else {
      c.source = Source::text;
      for (const auto& [extra_name, values] : log.extra) {
        if (extra_name == name) {
          c.text = &values;
        }
      }
      if (c.text == nullptr) {
        refuse("column '" + name + "' is listed but the log holds no data for it");
      }
      ++extras_used;
    }
    if (name.empty() || name.find_first_of(", \t\n\r") != std::string::npos) {
      refuse("column name '" + name + "' cannot be written");
    }
    for (const auto& earlier : out) {
      if (earlier.name == name) {
        refuse("column '" + name + "' listed twice");
      }
    }
    out.push_back(c);
  }
  for (const auto& spec : required_columns) {
    bool listed = false;
    for (const auto& c : out) {
      listed = listed || c.name == spec.name;
    }
    if (!listed) {
      refuse("required column '" + std::string(spec.name) + "' is not in the column list");
    }
  }
  if (extras_used != log.extra.size() || (!log.setpoint_rpm.empty() && !setpoint_used) ||
      (!log.rep.empty() && !rep_used)) {
    refuse("the log holds a column that its column list leaves out; nothing is dropped silently");
  }
  const std::size_t rows = log.t_s.size();
  auto check_rows = [&](std::size_t n, const std::string& name) {
    if (n != rows) {
      refuse("column '" + name + "' has " + std::to_string(n) + " rows, t_s has " + std::to_string(rows));
    }
  };
  for (const auto& c : out) {
    if (c.numbers) {
      check_rows(c.numbers->size(), c.name);
    }
    if (c.text) {
      check_rows(c.text->size(), c.name);
    }
    if (c.source == Source::phase) {
      check_rows(log.phase.size(), c.name);
    }
    if (c.source == Source::rep) {
      check_rows(log.rep.size(), c.name);
    }
  }
  return out;
}

}  // namespace

void write_forcelog(const ForceLog& log, std::ostream& out) {
  const auto metadata = metadata_to_write(log);
  const auto columns = columns_to_write(log);
  for (const auto& [key, value] : metadata) {
    check_text(value, "metadata '" + key + "'", false);
  }
  for (const auto& c : columns) {
    if (c.text) {
      for (const auto& v : *c.text) {
        check_text(v, "a field of column '" + c.name + "'", true);
      }
    }
  }

  std::string buffer;
  buffer.reserve(std::size_t{1} << 20);
  for (const auto& [key, value] : metadata) {
    buffer.append("# ").append(key).append(": ").append(value).append("\n");
  }
  for (std::size_t c = 0; c < columns.size(); ++c) {
    buffer.append(c ? "," : "").append(columns[c].name);
  }
  buffer += '\n';
  const std::size_t rows = log.t_s.size();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c) {
        buffer += ',';
      }
      const auto& col = columns[c];
      switch (col.source) {
        case Source::numbers:
          detail::append_shortest(buffer, (*col.numbers)[r]);
          break;
        case Source::phase:
          buffer += to_string(log.phase[r]);
          break;
        case Source::rep:
          buffer += std::to_string(log.rep[r]);
          break;
        case Source::text:
          buffer += (*col.text)[r];
          break;
      }
    }
    buffer += '\n';
    if (buffer.size() > (std::size_t{1} << 20) - 4096) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  if (!out) {
    throw std::runtime_error("write_forcelog: the output stream failed");
  }
}

void write_forcelog(const ForceLog& log, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary);
  if (!out) {
    throw std::runtime_error(file.string() + ": cannot open for writing");
  }
  write_forcelog(log, out);
  out.close();
  if (!out) {
    throw std::runtime_error(file.string() + ": write failed");
  }
}

std::string number_text(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

double recorded_value(double v, int decimals) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  double out = 0;
  std::from_chars(buf, end, out);
  return out;
}

}  // namespace rheo::forcelog
