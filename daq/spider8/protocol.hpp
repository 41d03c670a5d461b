#pragma once
// The SPIDER8 host protocol as bytes: command lines, replies, the binary measurement block, and
// the code tables. No I/O, no clock; the driver and the simulator share it, and it is fuzzed.
// Source: docs/reference/spider8-protocol.md (HBM "Spider8 command Help" [CMD], itom driver [ITOM]).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rheo::daq::spider8 {

// A reply that is not what the protocol allows at that point. what() names the bytes.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int channels_per_device = 10;            // 0-7 analog, 8 digital I/O, 9 auxiliary [CMD]
inline constexpr int all_channels = 100;                  // ACT100,... addresses every channel [CMD ACT]
inline constexpr std::int32_t full_scale_digits = 25000;  // ±25000 digits = ± range (§5)

// EST? codes and their meaning [CMD EST].
namespace code {
inline constexpr int none = 0;
inline constexpr int reset_state = 10000;
inline constexpr int parity = 10001;
inline constexpr int unknown_command = 10003;
inline constexpr int parameter_count = 10004;
inline constexpr int parameter_value = 10005;
inline constexpr int filter_frequency = 10006;
inline constexpr int overload = 10007;
inline constexpr int not_executable = 10008;
inline constexpr int omb = 10009;
inline constexpr int channel_selection = 10010;
inline constexpr int measuring = 10011;
inline constexpr int trigger = 10012;
inline constexpr int filter_moved = 10021;
inline constexpr int tare_failed = 10022;
}  // namespace code
// "parity error", "unknown command", ...; "unknown code N" for codes not in the table.
std::string describe_code(int code);
// 10021/10025 (filter moved) and 10022 (tare outside ±26000): the command was carried out.
bool is_warning(int code);

// ACT modes [CMD ACT].
namespace act_mode {
inline constexpr int passive = 6200;
inline constexpr int measure = 6201;
inline constexpr int tare = 6202;
inline constexpr int measure_and_tare = 6203;
}  // namespace act_mode

// ASA transducer modes and ranges [CMD ASA, §4].
namespace asa_mode {
inline constexpr int full_bridge = 350;
inline constexpr int half_bridge = 351;
inline constexpr int quarter_bridge = 352;
inline constexpr int voltage = 420;
}  // namespace asa_mode

// MSV trigger modes [CMD MSV].
inline constexpr int trigger_now = 6100;

enum class Filter { mean = 140, butterworth = 141, bessel = 142 };
inline constexpr int no_filter_cutoff = 1199;  // ASF140,1199: mean filter off

// ICR code <-> samples per second (§4). nullopt for a rate or code not in the table.
std::optional<int> icr_code(double rate_hz);
std::optional<double> icr_rate_hz(int code);
std::span<const std::pair<int, double>> icr_table();
// ASF cut-off code <-> Hz (§4).
std::optional<int> cutoff_code(double cutoff_hz);
std::optional<double> cutoff_hz(int code);
// The cut-offs allowed at a sample rate (§4 table; the starred ones are absent on Spider8-30).
std::vector<double> allowed_cutoffs_hz(double rate_hz, bool spider8_30 = false);
// Bridge range code (700-703) <-> mV/V.
std::optional<int> bridge_range_code(double range_mV_per_V);
std::optional<double> bridge_range_mV_per_V(int code);
std::optional<int> bridge_mode(std::string_view bridge);  // "full" -> 350, "half" -> 351, "quarter" -> 352

// Command lines sent by the host, each ending in LF (§1 Terminators).
namespace command {
std::string est();                                               // EST?
std::string idn();                                               // IDN?
std::string idn(int device);                                     // IDN?3 (100 = every chained device)
std::string aid();                                               // AID?
std::string act(int channel, int mode);                          // ACT0,6203
std::string asa(int channel, int mode, int range);               // ASA0,350,700
std::string icr(int code);                                       // ICR6305
std::string asf(Filter filter, int cutoff);                      // ASF142,941
std::string bdr(int code);                                       // BDR1415
std::string bdp(bool even_parity);                               // BDP1351 (even) / BDP1350 (none)
std::string tar();                                               // TAR
std::string msv(long rows, long pre, int trigger, long cycles);  // MSV0,1,6100,1
std::string msv_query();                                         // MSV?
std::string omb_query(long rows);                                // OMB?10
std::string stp();                                               // STP
std::string omb_move(long rows);                                 // OMB-10: move the read pointer (re-read)
std::string tav_query(int channel);                              // TAV?0
std::string tav(int channel, long digits);                       // TAV0,-120
}  // namespace command

// A command line as the device parses it: 3-letter name (upper-cased), '?' for a query, the
// comma-separated parameters with spaces removed. Quoted strings keep their text.
struct Command {
  std::string name;
  bool query = false;
  std::vector<std::string> params;

  // Parameter i as an integer (floats rounded, §1 Syntax); nullopt if absent or not a number.
  std::optional<long> integer(std::size_t i) const;
};
// nullopt when the line does not start with three letters (the device answers "?", 10003).
std::optional<Command> parse_command(std::string_view line);

// Replies sent by the device, each ending in CR LF.
namespace reply {
std::string ok();                                   // "0"
std::string refused();                              // "?"
std::string number(long value);                     // "10000"
std::string numbers(std::span<const long> values);  // "6,10,0"
std::string quoted(std::string_view text);          // "\"HBM,Spider8...\""
// "#0", values as signed 16-bit little-endian, CR LF (§5).
std::vector<std::uint8_t> block(std::span<const std::int16_t> values);
}  // namespace reply

// The answer to a setup command: "0" = done, "?" = refused (read EST? for why), or a code.
struct SetupReply {
  enum class Kind { ok, refused, code } kind = Kind::ok;
  int code = 0;  // for Kind::code (warnings 10021/10022/10025 and, from EST?, errors)
};
SetupReply parse_setup_reply(std::string_view line);
// "6,10,0" -> {6,10,0}. Throws ProtocolError naming the line.
std::vector<long> parse_numbers(std::string_view line);
// "\"HBM,Spider8-55/01,F00197,P24\"" -> HBM,Spider8-55/01,F00197,P24.
std::string parse_quoted(std::string_view line);

struct MeasurementStatus {
  int status = 0;  // 0 none, 1 settling, 2 pre-trigger, 3 awaiting trigger, 4 post-trigger, 5 error, 6 done
  long rows = 0;   // measnum: rows stored and not yet read, per channel
  long pre_rows = 0;
};
MeasurementStatus parse_msv_status(std::string_view line);
// AID? -> (channel, module type) pairs (§6).
std::vector<std::pair<int, int>> parse_aid(std::string_view line);
// Identity parts of IDN? (maker, type, serial, firmware).
struct Identity {
  std::string maker, type, serial, firmware;
  std::string text;  // as sent, without quotes
};
Identity parse_identity(std::string_view line);
std::string describe_module(int type);  // 5053 -> "SR55 carrier-frequency module"

// Framing of what arrives. A reply is a text line up to CR LF, or a binary block whose length
// the host knows from the request (2 * values + 4): the block is counted, never scanned, since
// its values contain every byte including CR, LF and '#'.
enum class Framing { incomplete, complete, malformed };

struct LineFrame {
  Framing framing = Framing::incomplete;
  std::size_t consumed = 0;  // bytes to drop from the buffer (complete or malformed)
  std::string text;          // without CR LF
  std::string problem;       // for malformed
};
// A line is printable ASCII ended by CR LF (a bare LF is accepted). Garbage before the line, or a
// line longer than max_length, is malformed; `consumed` then skips past the next LF.
LineFrame take_line(std::span<const std::uint8_t> buffer, std::size_t max_length = 256);

struct BlockFrame {
  Framing framing = Framing::incomplete;
  std::size_t consumed = 0;
  std::vector<std::int16_t> values;
  std::string problem;
};
// Expects "#0", exactly 2 * values bytes, CR LF.
BlockFrame take_block(std::span<const std::uint8_t> buffer, std::size_t values);
// Signed 16-bit little-endian: u = L + 256 H; minus 65536 if u > 32767 (§5).
std::int16_t decode_value(std::uint8_t low, std::uint8_t high);

// electrical = range * digits / 25000 (§5 Scaling).
inline double digits_to_mV_per_V(std::int32_t digits, double range_mV_per_V) {
  return range_mV_per_V * static_cast<double>(digits) / static_cast<double>(full_scale_digits);
}

}  // namespace rheo::daq::spider8
