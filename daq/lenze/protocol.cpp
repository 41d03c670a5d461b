#include "daq/lenze/protocol.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>

namespace rheo::daq::lenze {
namespace {

// C1/C2 of standard addressing [2102 p.48; SMV p.13]:
// C1 = 48 + (code mod 790) div 10, C2 = 48 + (code mod 790) mod 10 + 10 (code div 790).
constexpr int code_block = 790;

bool is_upper_hex(char c) { return (c >= '0' && c <= '9') || (c >= 'A' && c <= 'F'); }
int hex_digit_value(char c) { return c <= '9' ? c - '0' : c - 'A' + 10; }
char hex_char(unsigned nibble) { return "0123456789ABCDEF"[nibble & 0xFu]; }
bool is_visible(std::uint8_t b) { return b >= 0x20 && b <= 0x7E; }

std::string show_byte(std::uint8_t b) {
  if (is_visible(b)) return fmt::format("'{}' (0x{:02X})", static_cast<char>(b), b);
  return fmt::format("0x{:02X}", b);
}

std::string to_hex(std::uint32_t number, unsigned digits) {
  std::string out(digits, '0');
  for (unsigned i = 0; i < digits; ++i) out[digits - 1 - i] = hex_char(number >> (4 * i));
  return out;
}

void append(Bytes& out, std::string_view chars) { out.insert(out.end(), chars.begin(), chars.end()); }

void append_address(Bytes& out, int address) {
  check_address(address);
  out.push_back(static_cast<std::uint8_t>('0' + address / 10));
  out.push_back(static_cast<std::uint8_t>('0' + address % 10));
}

void append_block(Bytes& out, std::string_view body) {
  std::size_t first = out.size();
  append(out, body);
  out.push_back(ctl::etx);
  out.push_back(block_check(std::span(out).subspan(first)));
}

// Splits C1 C2 (or ! CH1..CH4 SC1 SC2) from the value field of a frame.
std::optional<std::size_t> code_length(std::string_view frame) {
  std::size_t n = !frame.empty() && frame[0] == '!' ? 7 : 2;
  if (frame.size() < n) return std::nullopt;
  return n;
}

}  // namespace

bool is_group_address(int address) { return address % 10 == 0; }

void check_address(int address) {
  if (address < 0 || address > max_address)
    throw ProtocolError(fmt::format("LECOM address {}: expected 0-99 (C0009)", address));
}

std::string encode_code(const CodeRef& code) {
  if (code.subcode < 0 || code.subcode > max_subcode)
    throw ProtocolError(fmt::format("subcode {}: expected 0-{}", code.subcode, max_subcode));
  bool standard = !code.extended && code.subcode == 0 && code.code >= 0 && code.code <= max_standard_code;
  if (standard) {
    int rest = code.code % code_block;
    return {static_cast<char>(48 + rest / 10), static_cast<char>(48 + rest % 10 + 10 * (code.code / code_block))};
  }
  if (code.code < 0 || code.code > max_extended_code)
    throw ProtocolError(fmt::format("code {}: expected 0-{}", code.code, max_extended_code));
  return "!" + to_hex(static_cast<std::uint32_t>(code.code), 4) + to_hex(static_cast<std::uint32_t>(code.subcode), 2);
}

std::optional<CodeRef> decode_code(std::string_view chars) {
  if (chars.size() == 2) {
    int tens = chars[0] - 48;
    int k = chars[1] - 48;
    if (tens < 0 || tens > (code_block - 1) / 10 || k < 0 || k > 79) return std::nullopt;
    int code = (k / 10) * code_block + tens * 10 + k % 10;
    if (code > max_standard_code) return std::nullopt;
    return CodeRef{code, 0, false};
  }
  if (chars.size() == 7 && chars[0] == '!') {
    int number = 0;
    for (std::size_t i = 1; i < 7; ++i) {
      if (!is_upper_hex(chars[i])) return std::nullopt;
      number = number * 16 + hex_digit_value(chars[i]);
    }
    return CodeRef{number >> 8, number & 0xFF, true};
  }
  return std::nullopt;
}

std::string code_label(const CodeRef& code) {
  if (code.subcode != 0 || code.extended) return fmt::format("C{:04d}/{}", code.code, code.subcode);
  return fmt::format("C{:04d}", code.code);
}

CodeRef parse_code_label(std::string_view text) {
  auto bad = [&](std::string_view why) {
    return ProtocolError(fmt::format("code '{}': {} (expected e.g. C0050, 50 or C1002/3)", text, why));
  };
  if (!text.empty() && text[0] == '!') {
    if (auto c = decode_code(text)) return *c;
    throw bad("not ! + 4 upper-case hex digits of code + 2 of subcode");
  }
  std::string_view rest = text;
  if (!rest.empty() && (rest[0] == 'C' || rest[0] == 'c')) rest.remove_prefix(1);
  auto read_number = [&](std::string_view digits, long max, std::string_view what) {
    if (digits.empty() || digits.size() > 5) throw bad(fmt::format("{} must be 1-5 digits", what));
    long n = 0;
    for (char c : digits) {
      if (c < '0' || c > '9') throw bad(fmt::format("{} has a non-digit '{}'", what, c));
      n = n * 10 + (c - '0');
    }
    if (n > max) throw bad(fmt::format("{} {} is above {}", what, n, max));
    return static_cast<int>(n);
  };
  std::size_t slash = rest.find('/');
  CodeRef code;
  code.code = read_number(rest.substr(0, slash), max_extended_code, "code number");
  if (slash != std::string_view::npos) {
    code.subcode = read_number(rest.substr(slash + 1), max_subcode, "subcode");
    code.extended = true;
  } else if (code.code > max_standard_code) {
    code.extended = true;
  }
  return code;
}

Value Value::decimal(double number) {
  if (!std::isfinite(number)) throw ProtocolError("VD value: not a finite number");
  double scaled = std::round(number * 10000.0);
  if (scaled > static_cast<double>(max_decimal_ten_thousandths) ||
      scaled < static_cast<double>(min_decimal_ten_thousandths))
    throw ProtocolError(fmt::format("VD value {}: outside -214748.3648..214748.3647", number));
  return fixed(static_cast<std::int64_t>(scaled));
}

Value Value::fixed(std::int64_t ten_thousandths) {
  if (ten_thousandths > max_decimal_ten_thousandths || ten_thousandths < min_decimal_ten_thousandths)
    throw ProtocolError(fmt::format("VD value {}e-4: outside -214748.3648..214748.3647", ten_thousandths));
  Value v;
  v.format = Format::decimal;
  v.ten_thousandths = ten_thousandths;
  return v;
}

Value Value::hex_word(std::uint16_t word) { return hex_value(word, 4); }

Value Value::hex_value(std::uint32_t number, unsigned digits) {
  if (digits != 2 && digits != 4 && digits != 8)
    throw ProtocolError(fmt::format("VH value: {} digits, expected 2, 4 or 8", digits));
  if (digits < 8 && number >= (1u << (4 * digits)))
    throw ProtocolError(fmt::format("VH value 0x{:X} does not fit in {} hex digits", number, digits));
  Value v;
  v.format = Format::hex;
  v.hex = number;
  v.hex_digits = digits;
  return v;
}

Value Value::string(std::string text) {
  for (char c : text)
    if (!is_visible(static_cast<std::uint8_t>(c)))
      throw ProtocolError("VS value: only visible ASCII characters are allowed");
  Value v;
  v.format = Format::string;
  v.text = std::move(text);
  return v;
}

double Value::number() const {
  if (format == Format::decimal) return static_cast<double>(ten_thousandths) / 10000.0;
  if (format == Format::hex) return static_cast<double>(hex);
  throw ProtocolError("a VS or VO value has no number");
}

std::string encode_value(const Value& value) {
  switch (value.format) {
    case Value::Format::decimal: {
      std::int64_t v = Value::fixed(value.ten_thousandths).ten_thousandths;
      std::uint64_t magnitude = v < 0 ? static_cast<std::uint64_t>(-v) : static_cast<std::uint64_t>(v);
      std::string out = v < 0 ? "-" : "";
      out += std::to_string(magnitude / 10000);
      std::uint64_t decimals = magnitude % 10000;
      if (decimals != 0) {
        std::string d = fmt::format("{:04d}", decimals);
        d.erase(d.find_last_not_of('0') + 1);
        out += "." + d;  // "send 1, not 1." [2102 p.50]
      }
      return out;
    }
    case Value::Format::hex:
      return "H" + to_hex(Value::hex_value(value.hex, value.hex_digits).hex, value.hex_digits);
    case Value::Format::string:
      return "S" + Value::string(value.text).text;
    case Value::Format::octets: {
      std::string out = "O";
      for (std::uint8_t b : value.octets) {
        out += hex_char(b >> 4);
        out += hex_char(b);
      }
      return out;
    }
  }
  throw ProtocolError("value of unknown format");
}

Value decode_value(std::string_view field) {
  auto bad = [&](std::size_t at, std::string_view expected) {
    std::string got = at < field.size() ? show_byte(static_cast<std::uint8_t>(field[at])) : "the end";
    return ProtocolError(
        fmt::format("value field '{}', character {}: expected {}, got {}", field, at + 1, expected, got));
  };
  if (field.empty()) throw ProtocolError("empty value field: expected VD, H..., S... or O...");
  char kind = field[0];
  if (kind == 'H') {
    std::size_t digits = field.size() - 1;
    if (digits != 2 && digits != 4 && digits != 8) throw bad(field.size(), "2, 4 or 8 hex digits after H");
    std::uint32_t n = 0;
    for (std::size_t i = 1; i < field.size(); ++i) {
      if (!is_upper_hex(field[i])) throw bad(i, "an upper-case hex digit");
      n = n * 16u + static_cast<std::uint32_t>(hex_digit_value(field[i]));
    }
    return Value::hex_value(n, static_cast<unsigned>(digits));
  }
  if (kind == 'S') {
    for (std::size_t i = 1; i < field.size(); ++i)
      if (!is_visible(static_cast<std::uint8_t>(field[i]))) throw bad(i, "a visible ASCII character");
    return Value::string(std::string(field.substr(1)));
  }
  if (kind == 'O') {
    std::size_t digits = field.size() - 1;
    if (digits == 0 || digits % 2 != 0) throw bad(field.size(), "an even, non-zero number of hex digits after O");
    Value v;
    v.format = Value::Format::octets;
    for (std::size_t i = 1; i < field.size(); i += 2) {
      if (!is_upper_hex(field[i])) throw bad(i, "an upper-case hex digit");
      if (!is_upper_hex(field[i + 1])) throw bad(i + 1, "an upper-case hex digit");
      v.octets.push_back(static_cast<std::uint8_t>(hex_digit_value(field[i]) * 16 + hex_digit_value(field[i + 1])));
    }
    return v;
  }
  // VD: optional '-', 1-6 integer digits, optionally '.' and 1-4 decimals [2102 p.50].
  std::size_t i = 0;
  bool negative = field[0] == '-';
  if (negative) ++i;
  std::int64_t integer = 0;
  std::size_t integer_digits = 0;
  while (i < field.size() && field[i] >= '0' && field[i] <= '9') {
    if (++integer_digits > 6) throw bad(i, "at most 6 integer digits");
    integer = integer * 10 + (field[i] - '0');
    ++i;
  }
  if (integer_digits == 0) throw bad(i, "a digit (VD), H, S or O");
  std::int64_t decimals = 0;
  if (i < field.size()) {
    if (field[i] != '.') throw bad(i, "a digit or '.'");
    ++i;
    std::size_t decimal_digits = 0;
    while (i < field.size() && field[i] >= '0' && field[i] <= '9') {
      if (++decimal_digits > 4) throw bad(i, "at most 4 decimals");
      decimals = decimals * 10 + (field[i] - '0');
      ++i;
    }
    if (decimal_digits == 0) throw bad(i, "a decimal after '.' (a whole number is sent without the point)");
    if (i < field.size()) throw bad(i, "a decimal digit or the end");
    for (std::size_t d = decimal_digits; d < 4; ++d) decimals *= 10;
  }
  std::int64_t magnitude = integer * 10000 + decimals;
  std::int64_t v = negative ? -magnitude : magnitude;
  if (v > max_decimal_ten_thousandths || v < min_decimal_ten_thousandths)
    throw ProtocolError(fmt::format("value field '{}': outside the VD range -214748.3648..214748.3647", field));
  return Value::fixed(v);
}

std::uint8_t block_check(std::span<const std::uint8_t> bytes) {
  std::uint8_t bcc = 0;
  for (std::uint8_t b : bytes) bcc ^= b;
  return bcc;
}

Bytes encode(const ReadRequest& request) {
  Bytes out{ctl::eot};
  append_address(out, request.address);
  append(out, encode_code(request.code));
  out.push_back(ctl::enq);
  return out;
}

Bytes encode(const WriteRequest& request) {
  Bytes out{ctl::eot};
  append_address(out, request.address);
  out.push_back(ctl::stx);
  append_block(out, encode_code(request.code) + encode_value(request.value));
  return out;
}

Bytes encode(const Reply& reply) {
  switch (reply.kind) {
    case ReplyKind::ack:
      return {ctl::ack};
    case ReplyKind::nak:
      return {ctl::nak};
    case ReplyKind::value: {
      Bytes out{ctl::stx};
      append_block(out, encode_code(reply.code) + encode_value(reply.value));
      return out;
    }
    case ReplyKind::check_error: {
      Bytes out{ctl::stx};
      append_block(out, encode_code(reply.code) + "?");
      return out;
    }
    case ReplyKind::unknown_code: {
      Bytes out{ctl::stx};
      append(out, encode_code(reply.code));
      out.push_back(ctl::eot);
      return out;
    }
  }
  throw ProtocolError("reply of unknown kind");
}

std::string_view to_string(ReplyKind kind) {
  switch (kind) {
    case ReplyKind::ack:
      return "ACK";
    case ReplyKind::nak:
      return "NAK";
    case ReplyKind::value:
      return "value";
    case ReplyKind::check_error:
      return "'?' (drive saw a check-sum or parity error)";
    case ReplyKind::unknown_code:
      return "EOT (no such code)";
  }
  return "?";
}

ReplyDecoder::Status ReplyDecoder::fail(std::string problem) {
  state_ = State::done;
  error_ = std::move(problem);
  return Status::malformed;
}

ReplyDecoder::Status ReplyDecoder::finish_frame(std::uint8_t received_bcc, bool has_bcc) {
  state_ = State::done;
  if (has_bcc) {
    std::uint8_t expected = block_check(frame_);
    if (expected != received_bcc)
      return fail(fmt::format("reply BCC 0x{:02X}, expected 0x{:02X} (XOR of C1..ETX)", received_bcc, expected));
    frame_.pop_back();  // ETX
  }
  std::string_view frame(reinterpret_cast<const char*>(frame_.data()), frame_.size());
  auto n = code_length(frame);
  if (!n) return fail(fmt::format("reply frame '{}': too short for the code characters", frame));
  auto code = decode_code(frame.substr(0, *n));
  if (!code) return fail(fmt::format("reply frame '{}': '{}' is not a code", frame, frame.substr(0, *n)));
  std::string_view field = frame.substr(*n);
  reply_ = Reply{};
  reply_.code = *code;
  if (!has_bcc) {
    if (!field.empty()) return fail(fmt::format("reply frame '{}': EOT after a value", frame));
    reply_.kind = ReplyKind::unknown_code;
    return Status::complete;
  }
  if (field == "?") {
    reply_.kind = ReplyKind::check_error;
    return Status::complete;
  }
  try {
    reply_.value = decode_value(field);
  } catch (const ProtocolError& e) {
    return fail(e.what());
  }
  reply_.kind = ReplyKind::value;
  return Status::complete;
}

ReplyDecoder::Status ReplyDecoder::feed(std::uint8_t byte) {
  std::size_t at = offset_++;
  switch (state_) {
    case State::start:
      if (byte == ctl::ack || byte == ctl::nak) {
        state_ = State::done;
        reply_ = Reply{};
        reply_.kind = byte == ctl::ack ? ReplyKind::ack : ReplyKind::nak;
        return Status::complete;
      }
      if (byte == ctl::stx) {
        state_ = State::frame;
        return Status::incomplete;
      }
      return fail(fmt::format("reply byte {}: expected ACK, NAK or STX, got {}", at + 1, show_byte(byte)));
    case State::frame:
      if (byte == ctl::etx) {
        frame_.push_back(byte);
        state_ = State::bcc;
        return Status::incomplete;
      }
      if (byte == ctl::eot) return finish_frame(0, false);
      if (!is_visible(byte))
        return fail(
            fmt::format("reply byte {}: expected a visible character, ETX or EOT, got {}", at + 1, show_byte(byte)));
      if (frame_.size() >= max_frame_chars)
        return fail(fmt::format("reply longer than {} characters without ETX", max_frame_chars));
      frame_.push_back(byte);
      return Status::incomplete;
    case State::bcc:
      return finish_frame(byte, true);
    case State::done:
      return fail(fmt::format("reply byte {}: {} after the end of the reply", at + 1, show_byte(byte)));
  }
  return Status::malformed;
}

ReplyDecoder::Status ReplyDecoder::feed(std::span<const std::uint8_t> bytes, std::size_t* consumed) {
  Status status = state_ == State::done ? Status::complete : Status::incomplete;
  std::size_t used = 0;
  while (used < bytes.size() && state_ != State::done) status = feed(bytes[used++]);
  if (consumed) *consumed = used;
  return status;
}

void ReplyDecoder::reset() {
  state_ = State::start;
  frame_.clear();
  reply_ = Reply{};
  error_.clear();
  offset_ = 0;
}

void RequestDecoder::drop() {
  ++garbled_;
  state_ = State::idle;
  frame_.clear();
}

void RequestDecoder::reset() {
  state_ = State::idle;
  frame_.clear();
  address_ = 0;
}

std::optional<DecodedRequest> RequestDecoder::feed(std::uint8_t byte) {
  if (byte == ctl::eot && state_ != State::write_bcc) {
    if (state_ != State::idle) drop();
    state_ = State::address2;
    address_ = -1;
    return std::nullopt;
  }
  switch (state_) {
    case State::idle:
      return std::nullopt;  // the host's ACK/NAK continuations and line noise between telegrams
    case State::address2:
      if (byte < '0' || byte > '9') {
        drop();
        return std::nullopt;
      }
      if (address_ < 0) {
        address_ = byte - '0';
      } else {
        address_ = address_ * 10 + (byte - '0');
        state_ = State::body;
      }
      return std::nullopt;
    case State::body:
      if (byte == ctl::stx) {
        state_ = State::write_frame;
        return std::nullopt;
      }
      if (!is_visible(byte)) {
        drop();
        return std::nullopt;
      }
      frame_.push_back(byte);
      state_ = State::read_code;
      return std::nullopt;
    case State::read_code: {
      if (byte == ctl::enq) {
        std::string_view chars(reinterpret_cast<const char*>(frame_.data()), frame_.size());
        auto code = decode_code(chars);
        if (!code) {
          drop();
          return std::nullopt;
        }
        DecodedRequest r;
        r.kind = DecodedRequest::Kind::read;
        r.address = address_;
        r.code = *code;
        reset();
        return r;
      }
      if (!is_visible(byte) || frame_.size() >= 7) {
        drop();
        return std::nullopt;
      }
      frame_.push_back(byte);
      return std::nullopt;
    }
    case State::write_frame:
      if (byte == ctl::etx) {
        frame_.push_back(byte);
        state_ = State::write_bcc;
        return std::nullopt;
      }
      if (!is_visible(byte) || frame_.size() >= max_frame_chars) {
        drop();
        return std::nullopt;
      }
      frame_.push_back(byte);
      return std::nullopt;
    case State::write_bcc: {
      DecodedRequest r;
      r.address = address_;
      r.kind = DecodedRequest::Kind::bad_write;
      std::uint8_t expected = block_check(frame_);
      frame_.pop_back();
      std::string_view frame(reinterpret_cast<const char*>(frame_.data()), frame_.size());
      auto n = code_length(frame);
      std::optional<CodeRef> code = n ? decode_code(frame.substr(0, *n)) : std::nullopt;
      if (code) r.code = *code;
      if (expected != byte) {
        r.problem = fmt::format("BCC 0x{:02X}, expected 0x{:02X}", byte, expected);
      } else if (!code) {
        r.problem = fmt::format("frame '{}' does not start with code characters", frame);
      } else {
        try {
          r.value = decode_value(frame.substr(*n));
          r.kind = DecodedRequest::Kind::write;
        } catch (const ProtocolError& e) {
          r.problem = e.what();
        }
      }
      reset();
      return r;
    }
  }
  return std::nullopt;
}

}  // namespace rheo::daq::lenze
