#include "daq/spider8/protocol.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>

namespace rheo::daq::spider8 {

namespace {

constexpr std::array<std::pair<int, double>, 21> icr_rates{{
    {6300, 1},   {6301, 2},    {6302, 5},    {6303, 10},   {6304, 25},   {6305, 50},   {6306, 60},
    {6307, 75},  {6308, 100},  {6309, 150},  {6310, 200},  {6311, 300},  {6312, 400},  {6313, 600},
    {6314, 800}, {6315, 1200}, {6316, 1600}, {6317, 2400}, {6318, 3200}, {6319, 4800}, {6320, 9600},
}};

constexpr std::array<std::pair<int, double>, 14> cutoffs{{
    {914, 0.1},
    {918, 0.25},
    {921, 0.5},
    {927, 1},
    {932, 2.5},
    {935, 5},
    {941, 10},
    {945, 20},
    {948, 40},
    {952, 75},
    {957, 150},
    {960, 300},
    {964, 600},
    {971, 1200},
}};

constexpr std::array<std::pair<int, double>, 4> bridge_ranges{{{700, 3}, {701, 12}, {702, 125}, {703, 500}}};

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

template <std::size_t N>
std::optional<int> find_code(const std::array<std::pair<int, double>, N>& table, double value) {
  for (const auto& [c, v] : table)
    if (same(v, value)) return c;
  return std::nullopt;
}

template <std::size_t N>
std::optional<double> find_value(const std::array<std::pair<int, double>, N>& table, int c) {
  for (const auto& [k, v] : table)
    if (k == c) return v;
  return std::nullopt;
}

std::string printable(std::string_view bytes) {
  std::string out;
  for (unsigned char c : bytes) {
    if (c >= 0x20 && c < 0x7f)
      out += static_cast<char>(c);
    else
      out += fmt::format("<{:02X}>", c);
  }
  return out;
}

std::string printable(std::span<const std::uint8_t> bytes) {
  return printable(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::optional<long> to_long(std::string_view text) {
  long value = 0;
  if (text.empty()) return std::nullopt;
  const char* first = text.data();
  if (*first == '+') ++first;
  const auto [end, ec] = std::from_chars(first, text.data() + text.size(), value);
  if (ec == std::errc{} && end == text.data() + text.size()) return value;
  return std::nullopt;
}

std::string line(std::string body) { return body + "\n"; }
std::string device_line(std::string body) { return body + "\r\n"; }

}  // namespace

std::string describe_code(int c) {
  switch (c) {
    case 0:
      return "no error";
    case 10000:
      return "reset state (EST? must come first)";
    case 10001:
      return "parity error";
    case 10002:
      return "system error";
    case 10003:
      return "unknown command";
    case 10004:
      return "wrong number of parameters";
    case 10005:
      return "wrong parameter value";
    case 10006:
      return "filter frequency error";
    case 10007:
      return "amplifier overload";
    case 10008:
      return "command not executable now";
    case 10009:
      return "OMB error";
    case 10010:
      return "channel selection error";
    case 10011:
      return "measuring error";
    case 10012:
      return "trigger error";
    case 10013:
      return "measuring range error";
    case 10014:
      return "taring error";
    case 10015:
      return "master lost slave";
    case 10020:
      return "flash-update mode";
    case 10021:
      return "warning: filter frequency moved";
    case 10022:
      return "warning: tare outside ±26000 digits";
    case 10025:
      return "warning: filter frequency moved";
    default:
      return fmt::format("unknown code {}", c);
  }
}

bool is_warning(int c) { return c == 10021 || c == 10022 || c == 10025; }

std::optional<int> icr_code(double rate_hz) { return find_code(icr_rates, rate_hz); }
std::optional<double> icr_rate_hz(int c) { return find_value(icr_rates, c); }
std::span<const std::pair<int, double>> icr_table() { return icr_rates; }
std::optional<int> cutoff_code(double hz) { return find_code(cutoffs, hz); }
std::optional<double> cutoff_hz(int c) { return find_value(cutoffs, c); }
std::optional<int> bridge_range_code(double mV_per_V) { return find_code(bridge_ranges, mV_per_V); }
std::optional<double> bridge_range_mV_per_V(int c) { return find_value(bridge_ranges, c); }

std::optional<int> bridge_mode(std::string_view bridge) {
  if (bridge == "full") return asa_mode::full_bridge;
  if (bridge == "half") return asa_mode::half_bridge;
  if (bridge == "quarter") return asa_mode::quarter_bridge;
  return std::nullopt;
}

std::vector<double> allowed_cutoffs_hz(double rate_hz, bool spider8_30) {
  // §4 "Allowed fc per rate": from 25/s up, four adjacent steps; below, fewer.
  struct Row {
    double min_rate;
    std::array<double, 4> fc;
    std::size_t count;
  };
  static constexpr std::array<Row, 14> rows{{
      {9600, {1200, 600, 300, 150}, 4},
      {4800, {600, 300, 150, 75}, 4},
      {2400, {300, 150, 75, 40}, 4},
      {1200, {150, 75, 40, 20}, 4},
      {600, {75, 40, 20, 10}, 4},
      {300, {40, 20, 10, 5}, 4},
      {150, {20, 10, 5, 2.5}, 4},
      {60, {10, 5, 2.5, 1}, 4},
      {50, {5, 2.5, 1, 0.5}, 4},
      {25, {2.5, 1, 0.5, 0.25}, 4},
      {10, {1, 0.5, 0.25, 0.1}, 4},
      {5, {0.5, 0.25, 0.1, 0}, 3},
      {2, {0.25, 0.1, 0, 0}, 2},
      {1, {0.1, 0, 0, 0}, 1},
  }};
  if (!icr_code(rate_hz)) return {};
  for (const auto& row : rows) {
    if (rate_hz + 1e-9 < row.min_rate) continue;
    std::vector<double> out(row.fc.begin(), row.fc.begin() + static_cast<std::ptrdiff_t>(row.count));
    if (spider8_30) std::erase_if(out, [](double fc) { return fc > 150; });
    return out;
  }
  return {};
}

namespace command {
std::string est() { return line("EST?"); }
std::string idn() { return line("IDN?"); }
std::string idn(int device) { return line(fmt::format("IDN?{}", device)); }
std::string aid() { return line("AID?"); }
std::string act(int channel, int mode) { return line(fmt::format("ACT{},{}", channel, mode)); }
std::string asa(int channel, int mode, int range) { return line(fmt::format("ASA{},{},{}", channel, mode, range)); }
std::string icr(int c) { return line(fmt::format("ICR{}", c)); }
std::string asf(Filter filter, int cutoff) { return line(fmt::format("ASF{},{}", static_cast<int>(filter), cutoff)); }
std::string bdr(int c) { return line(fmt::format("BDR{}", c)); }
std::string bdp(bool even_parity) { return line(even_parity ? "BDP1351" : "BDP1350"); }
std::string tar() { return line("TAR"); }
std::string msv(long rows, long pre, int trigger, long cycles) {
  return line(fmt::format("MSV{},{},{},{}", rows, pre, trigger, cycles));
}
std::string msv_query() { return line("MSV?"); }
std::string omb_query(long rows) { return line(fmt::format("OMB?{}", rows)); }
std::string stp() { return line("STP"); }
std::string omb_move(long rows) { return line(fmt::format("OMB{}", rows)); }
std::string tav_query(int channel) { return line(fmt::format("TAV?{}", channel)); }
std::string tav(int channel, long digits) { return line(fmt::format("TAV{},{}", channel, digits)); }
}  // namespace command

std::optional<long> Command::integer(std::size_t i) const {
  if (i >= params.size()) return std::nullopt;
  const auto& text = params[i];
  if (auto v = to_long(text)) return v;
  // Floats are accepted and rounded [CMD Syntax].
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(value) || std::abs(value) > 2.1e9)
    return std::nullopt;
  return std::lround(value);
}

std::optional<Command> parse_command(std::string_view text) {
  // Spaces are ignored everywhere except inside quoted strings [CMD Syntax].
  std::string compact;
  bool in_quotes = false;
  for (char c : text) {
    if (c == '"') in_quotes = !in_quotes;
    if (!in_quotes && (c == ' ' || c == '\r' || c == '\t')) continue;
    compact += c;
  }
  if (compact.size() < 3) return std::nullopt;
  Command cmd;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto c = static_cast<unsigned char>(compact[i]);
    if (!std::isalpha(c)) return std::nullopt;
    cmd.name += static_cast<char>(std::toupper(c));
  }
  std::string_view rest(compact);
  rest.remove_prefix(3);
  if (!rest.empty() && rest.front() == '?') {
    cmd.query = true;
    rest.remove_prefix(1);
  }
  if (rest.empty()) return cmd;
  std::string param;
  in_quotes = false;
  for (char c : rest) {
    if (c == '"') {
      in_quotes = !in_quotes;
      continue;
    }
    if (c == ',' && !in_quotes) {
      cmd.params.push_back(std::move(param));
      param.clear();
      continue;
    }
    param += c;
  }
  cmd.params.push_back(std::move(param));
  return cmd;
}

namespace reply {
std::string ok() { return device_line("0"); }
std::string refused() { return device_line("?"); }
std::string number(long value) { return device_line(std::to_string(value)); }
std::string numbers(std::span<const long> values) { return device_line(fmt::format("{}", fmt::join(values, ","))); }
std::string quoted(std::string_view text) { return device_line(fmt::format("\"{}\"", text)); }
std::vector<std::uint8_t> block(std::span<const std::int16_t> values) {
  std::vector<std::uint8_t> out;
  out.reserve(2 * values.size() + 4);
  out.push_back('#');
  out.push_back('0');
  for (std::int16_t v : values) {
    const auto u = static_cast<std::uint16_t>(v);
    out.push_back(static_cast<std::uint8_t>(u & 0xff));
    out.push_back(static_cast<std::uint8_t>(u >> 8));
  }
  out.push_back('\r');
  out.push_back('\n');
  return out;
}
}  // namespace reply

SetupReply parse_setup_reply(std::string_view text) {
  if (text == "?") return {SetupReply::Kind::refused, 0};
  const auto value = to_long(text);
  if (!value || *value < 0 || *value > 99999)
    throw ProtocolError(fmt::format("expected '0', '?' or a status code, got '{}'", printable(text)));
  if (*value == 0) return {SetupReply::Kind::ok, 0};
  return {SetupReply::Kind::code, static_cast<int>(*value)};
}

std::vector<long> parse_numbers(std::string_view text) {
  std::vector<long> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = text.find(',', start);
    const auto field = text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    const auto value = to_long(field);
    if (!value)
      throw ProtocolError(
          fmt::format("expected comma-separated integers, got '{}' (field {})", printable(text), out.size() + 1));
    out.push_back(*value);
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

std::string parse_quoted(std::string_view text) {
  if (text.size() < 2 || text.front() != '"' || text.back() != '"')
    throw ProtocolError(fmt::format("expected a quoted string, got '{}'", printable(text)));
  return std::string(text.substr(1, text.size() - 2));
}

MeasurementStatus parse_msv_status(std::string_view text) {
  const auto v = parse_numbers(text);
  if (v.size() != 3 || v[0] < 0 || v[0] > 6 || v[1] < 0 || v[2] < 0)
    throw ProtocolError(
        fmt::format("MSV?: expected 'status,measnum,prenum' with status 0-6, got '{}'", printable(text)));
  return {static_cast<int>(v[0]), v[1], v[2]};
}

std::vector<std::pair<int, int>> parse_aid(std::string_view text) {
  const auto v = parse_numbers(text);
  if (v.size() % 2 != 0)
    throw ProtocolError(fmt::format("AID?: expected channel,type pairs, got '{}'", printable(text)));
  std::vector<std::pair<int, int>> out;
  for (std::size_t i = 0; i < v.size(); i += 2) {
    if (v[i] < 0 || v[i] > 99 || v[i + 1] < 5050 || v[i + 1] > 5058)
      throw ProtocolError(
          fmt::format("AID?: pair {} ({},{}) is not a channel 0-99 with a type 5050-5058", i / 2 + 1, v[i], v[i + 1]));
    out.emplace_back(static_cast<int>(v[i]), static_cast<int>(v[i + 1]));
  }
  return out;
}

Identity parse_identity(std::string_view text) {
  Identity id;
  id.text = parse_quoted(text);
  std::array<std::string*, 4> parts{&id.maker, &id.type, &id.serial, &id.firmware};
  std::size_t start = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto comma = id.text.find(',', start);
    *parts[i] = id.text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return id;
}

std::string describe_module(int type) {
  switch (type) {
    case 5050:
      return "empty";
    case 5051:
      return "motherboard carrier-frequency channel with counter";
    case 5052:
      return "motherboard carrier-frequency channel";
    case 5053:
      return "SR55 carrier-frequency module";
    case 5054:
      return "SR01 DC module / Spider8-01 motherboard";
    case 5055:
      return "digital I/O";
    case 5056:
      return "auxiliary channel";
    case 5057:
      return "Spider8-30 motherboard";
    case 5058:
      return "SR30 module";
    default:
      return fmt::format("unknown module type {}", type);
  }
}

LineFrame take_line(std::span<const std::uint8_t> buffer, std::size_t max_length) {
  LineFrame frame;
  for (std::size_t i = 0; i < buffer.size(); ++i) {
    const auto c = buffer[i];
    if (c == '\n') {
      std::size_t end = i;
      if (end > 0 && buffer[end - 1] == '\r') --end;
      frame.consumed = i + 1;
      const auto body = buffer.first(end);
      const bool clean = std::all_of(body.begin(), body.end(), [](std::uint8_t b) { return b >= 0x20 && b < 0x7f; });
      if (!clean || end > max_length) {
        frame.framing = Framing::malformed;
        frame.problem = fmt::format("expected a printable reply line, got '{}'", printable(buffer.first(i + 1)));
        return frame;
      }
      frame.framing = Framing::complete;
      frame.text.assign(body.begin(), body.end());
      return frame;
    }
    if (i >= max_length + 1) {
      frame.framing = Framing::malformed;
      frame.consumed = i + 1;
      frame.problem = fmt::format("no line end within {} bytes: '{}'", max_length + 2,
                                  printable(buffer.first(std::min<std::size_t>(i + 1, 40))));
      return frame;
    }
  }
  return frame;
}

std::int16_t decode_value(std::uint8_t low, std::uint8_t high) {
  const int u = low + 256 * high;
  return static_cast<std::int16_t>(u > 32767 ? u - 65536 : u);
}

BlockFrame take_block(std::span<const std::uint8_t> buffer, std::size_t values) {
  BlockFrame frame;
  const std::size_t total = 2 * values + 4;
  if (!buffer.empty() && buffer[0] != '#') {
    frame.framing = Framing::malformed;
    frame.consumed = 1;
    frame.problem = fmt::format("expected '#0' to start a measurement block, got byte 0x{:02X}", buffer[0]);
    return frame;
  }
  if (buffer.size() >= 2 && buffer[1] != '0') {
    frame.framing = Framing::malformed;
    frame.consumed = 1;
    frame.problem = fmt::format("expected '#0' to start a measurement block, got '#' then 0x{:02X}", buffer[1]);
    return frame;
  }
  if (buffer.size() < total) return frame;
  if (buffer[total - 2] != '\r' || buffer[total - 1] != '\n') {
    frame.framing = Framing::malformed;
    frame.consumed = 1;
    frame.problem = fmt::format("measurement block of {} values: expected CR LF at bytes {}-{}, got 0x{:02X} 0x{:02X}",
                                values, total - 2, total - 1, buffer[total - 2], buffer[total - 1]);
    return frame;
  }
  frame.values.resize(values);
  for (std::size_t i = 0; i < values; ++i) frame.values[i] = decode_value(buffer[2 + 2 * i], buffer[3 + 2 * i]);
  frame.framing = Framing::complete;
  frame.consumed = total;
  return frame;
}

}  // namespace rheo::daq::spider8
