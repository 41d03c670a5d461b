#pragma once
// LECOM-A/B telegrams as a Lenze 8200 vector with a 2102 module speaks them: bytes <-> messages,
// no I/O and no clock. Every fact here is from docs/reference/lecom-protocol.md §1-2
// (Lenze EMF2102IB appendix 8.3, SMVector CMVLC401A).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rheo::daq::lenze {

namespace ctl {
inline constexpr std::uint8_t stx = 0x02;
inline constexpr std::uint8_t etx = 0x03;
inline constexpr std::uint8_t eot = 0x04;
inline constexpr std::uint8_t enq = 0x05;
inline constexpr std::uint8_t ack = 0x06;
inline constexpr std::uint8_t nak = 0x15;
}  // namespace ctl

using Bytes = std::vector<std::uint8_t>;

// A telegram, a value or a code that breaks the LECOM rules; what() says which byte and what was
// expected.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Drive address C0009: 0-99. 00 (all drives) and 10, 20 ... 90 are group addresses: never
// assigned to a drive and never answered [2102 p.27, p.56].
inline constexpr int max_address = 99;
bool is_group_address(int address);
void check_address(int address);  // throws ProtocolError outside 0-99

// A code number with its subcode. Standard addressing (two characters C1 C2) reaches codes
// 0-6229 without a subcode; extended addressing (`!` + 4 hex digits code + 2 hex digits subcode)
// reaches 0-65535 with subcodes 0-255 [2102 p.48-50].
struct CodeRef {
  int code = 0;
  int subcode = 0;
  bool extended = false;  // force `!` addressing even where C1 C2 would do

  bool operator==(const CodeRef&) const = default;
};

inline constexpr int max_standard_code = 6229;
inline constexpr int max_extended_code = 65535;
inline constexpr int max_subcode = 255;

// "46", ":5" for C0105, "!03EA00" for C1002/0. Throws ProtocolError for an out-of-range code.
std::string encode_code(const CodeRef& code);
// The inverse; nullopt when the characters are not a code (standard or extended).
std::optional<CodeRef> decode_code(std::string_view chars);
// "C0046", "C1002/3" (subcode shown only when non-zero or extended).
std::string code_label(const CodeRef& code);
// Reads "C0050", "c50", "50", "C1002/3", "!03EA03"; throws ProtocolError naming the text.
CodeRef parse_code_label(std::string_view text);

// A LECOM value field [2102 p.50-51; SMV p.16].
// VD decimal: signed, at most 6 integer and 4 decimal digits, kept exactly in ten-thousandths
// (the FIX32 resolution); VH hex: 2, 4 or 8 digits; VS string (drive to host only); VO octets.
struct Value {
  enum class Format { decimal, hex, string, octets };

  Format format = Format::decimal;
  std::int64_t ten_thousandths = 0;
  std::uint32_t hex = 0;
  unsigned hex_digits = 4;
  std::string text;
  Bytes octets;

  static Value decimal(double number);  // rounds to 4 decimals; throws outside the VD range
  static Value fixed(std::int64_t ten_thousandths);
  static Value hex_word(std::uint16_t word);
  static Value hex_value(std::uint32_t number, unsigned digits);
  static Value string(std::string text);

  // The number a decimal or hex value stands for; throws ProtocolError for strings and octets.
  double number() const;
  bool operator==(const Value&) const = default;
};

inline constexpr std::int64_t max_decimal_ten_thousandths = 2147483647;   // 214748.3647
inline constexpr std::int64_t min_decimal_ten_thousandths = -2147483648;  // -214748.3648

std::string encode_value(const Value& value);
// Throws ProtocolError naming the character that breaks the format.
Value decode_value(std::string_view field);

// XOR of C1 ... ETX (DIN 66219): the bytes after STX up to and including ETX [2102 p.52].
std::uint8_t block_check(std::span<const std::uint8_t> bytes_after_stx_through_etx);

// Host -> drive.
struct ReadRequest {  // RECEIVE: EOT AD1 AD2 C1 C2 ENQ
  int address = 1;
  CodeRef code;
};
struct WriteRequest {  // SEND: EOT AD1 AD2 STX C1 C2 V1..Vn ETX BCC
  int address = 1;
  CodeRef code;
  Value value;
};
Bytes encode(const ReadRequest& request);
Bytes encode(const WriteRequest& request);

// Drive -> host.
enum class ReplyKind {
  ack,           // ACK: the written value was taken
  nak,           // NAK: value unchanged (character error, invalid code, out of range)
  value,         // STX C1 C2 V ETX BCC
  check_error,   // STX C1 C2 ? ETX BCC: the drive found a BCC or parity error in the request
  unknown_code,  // STX C1 C2 EOT: the code does not exist
};
struct Reply {
  ReplyKind kind = ReplyKind::ack;
  CodeRef code;  // for value, check_error, unknown_code
  Value value;   // for value
};
Bytes encode(const Reply& reply);
std::string_view to_string(ReplyKind kind);

// Longest frame either side accepts between STX and ETX; VO/VS fields may reach 240 characters
// [2102 p.51], plus extended code characters.
inline constexpr std::size_t max_frame_chars = 256;

// Reassembles the drive's reply to one request from a byte stream.
class ReplyDecoder {
 public:
  enum class Status { incomplete, complete, malformed };

  Status feed(std::uint8_t byte);
  Status feed(std::span<const std::uint8_t> bytes, std::size_t* consumed = nullptr);
  const Reply& reply() const { return reply_; }
  const std::string& error() const { return error_; }
  void reset();

 private:
  enum class State { start, frame, bcc, done };
  Status fail(std::string problem);
  Status finish_frame(std::uint8_t received_bcc, bool has_bcc);

  State state_ = State::start;
  Bytes frame_;  // C1 ... ETX, or C1 ... before EOT
  Reply reply_;
  std::string error_;
  std::size_t offset_ = 0;
};

// Splits a byte stream into the host's requests, as a drive at one address hears them.
// EOT is a resynchronisation point anywhere outside a BCC position [2102 p.53].
struct DecodedRequest {
  enum class Kind {
    read,       // well-formed RECEIVE
    write,      // well-formed SEND with a good BCC and a valid value
    bad_write,  // SEND with a wrong BCC, bad code characters or a bad value: answer NAK
  };
  Kind kind = Kind::read;
  int address = 0;
  CodeRef code;
  Value value;
  std::string problem;  // for bad_write
};

class RequestDecoder {
 public:
  // Feeds one byte; returns a request when one is complete.
  std::optional<DecodedRequest> feed(std::uint8_t byte);
  // Number of telegrams thrown away as garbled (bad address, overlong, stray bytes).
  std::size_t garbled() const { return garbled_; }
  void reset();

 private:
  enum class State { idle, address2, body, read_code, write_frame, write_bcc };
  void drop();

  State state_ = State::idle;
  int address_ = 0;
  Bytes frame_;
  std::size_t garbled_ = 0;
};

}  // namespace rheo::daq::lenze
