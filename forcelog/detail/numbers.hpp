#pragma once
// Numbers of a force log: read with std::from_chars, written with std::to_chars in the shortest
// form that reads back to the same double.
#include <bit>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>

namespace rheo::forcelog::detail {

enum class NumberStatus { ok, not_a_number, not_finite, out_of_range };

// A decimal number as the spec allows it: optional sign, digits, '.', exponent; no spaces inside.
inline NumberStatus parse_double(std::string_view text, double& value) {
  const char* begin = text.data();
  const char* const end = begin + text.size();
  if (begin != end && *begin == '+') {
    ++begin;
    if (begin != end && *begin == '-') {
      return NumberStatus::not_a_number;
    }
  }
  if (begin == end) {
    return NumberStatus::not_a_number;
  }
  const auto [ptr, ec] = std::from_chars(begin, end, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    return NumberStatus::out_of_range;
  }
  if (ec != std::errc() || ptr != end) {
    return NumberStatus::not_a_number;
  }
  if (!std::isfinite(value)) {
    return NumberStatus::not_finite;
  }
  return NumberStatus::ok;
}

// How many of the eight characters in `chunk` (the first in the lowest byte) are decimal digits
// before the first one that is not; `t` gets chunk with the digits as their values (0-9).
// Digits become 0x00-0x09; a byte with a high nibble set, before or after adding 6, is not a
// digit. A carry out of a byte only comes from a non-digit and only spoils later bytes.
inline unsigned leading_digits(std::uint64_t chunk, std::uint64_t& t) {
  t = chunk ^ 0x3030303030303030;
  const std::uint64_t non_digits = (t | (t + 0x0606060606060606)) & 0xF0F0F0F0F0F0F0F0;
  return non_digits == 0 ? 8U : static_cast<unsigned>(std::countr_zero(non_digits)) / 8;
}

// The value of the first k (1-8) digits of `t` (as leading_digits left it): the digits moved to
// the top bytes (zeros in front), then summed pairwise, 8 digits in three multiplications (the
// SWAR conversion of fast_float and simdjson).
inline std::uint64_t digits_value(std::uint64_t t, unsigned k) {
  std::uint64_t v = (t & 0x0F0F0F0F0F0F0F0F) << (8 * (8 - k));
  v = v * 10 + (v >> 8);
  return (((v & 0x000000FF000000FF) * (100 + (1000000ULL << 32))) +
          (((v >> 16) & 0x000000FF000000FF) * (1 + (10000ULL << 32)))) >>
         32;
}

inline std::uint64_t load8(const char* p) {
  std::uint64_t chunk = 0;
  std::memcpy(&chunk, p, 8);
  return chunk;
}

// Reads the run of decimal digits at `p`, appending them to `w` (w = w * 10^k + digits; it wraps
// past 19 digits, which the caller counts and refuses), and returns where the run ends; eight
// bytes at a time where eight bytes are left before `end`.
inline const char* read_digits(const char* p, const char* const end, std::uint64_t& w) {
  static constexpr std::uint64_t powers[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};
  while (end - p >= 8) {
    std::uint64_t t = 0;
    const unsigned k = leading_digits(load8(p), t);
    if (k == 0) {
      return p;
    }
    w = w * powers[k] + digits_value(t, k);
    p += k;
    if (k < 8) {
      return p;
    }
  }
  while (p != end && static_cast<unsigned>(static_cast<unsigned char>(*p) - '0') < 10) {
    w = w * 10 + static_cast<unsigned>(*p - '0');
    ++p;
  }
  return p;
}

// The reader's number. Reads a number that starts at `p` and matches
//   [+-]? digits ('.' digits)? ([eE] [+-]? digits)?
// stopping at the first byte after it, and returns that position; returns nullptr for anything
// else (blanks, an empty field, "1.", ".5", "nan", "0x1", a number outside the range of a
// double...), where the caller falls back to the checking path, parse_double, which gives the
// exact message. Whatever it accepts, parse_double accepts with the same value, bit for bit:
// up to 19 digits with a mantissa w <= 2^53 and a power of ten 10^k with |k| <= 22, w and 10^k
// are exact doubles and one IEEE multiplication or division rounds w * 10^k correctly (Clinger's
// fast path), which is what std::from_chars returns too; every other number goes to
// std::from_chars itself.
inline const char* scan_any_number(const char* p, const char* const end, double& value) {
  static constexpr double powers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  bool negative = false;
  if (p != end && (*p == '-' || *p == '+')) {
    negative = *p == '-';
    ++p;
  }
  const char* const number = negative ? p - 1 : p;  // what std::from_chars is given: no '+'
  std::uint64_t w = 0;
  const char* const int_begin = p;
  p = read_digits(p, end, w);
  auto digits = p - int_begin;
  if (digits == 0) {
    return nullptr;
  }
  std::int64_t exponent = 0;
  if (p != end && *p == '.') {
    ++p;
    const char* const frac_begin = p;
    p = read_digits(p, end, w);
    if (p == frac_begin) {
      return nullptr;
    }
    digits += p - frac_begin;
    exponent = -(p - frac_begin);
  }
  if (p != end && (*p == 'e' || *p == 'E')) {
    ++p;
    bool exp_negative = false;
    if (p != end && (*p == '-' || *p == '+')) {
      exp_negative = *p == '-';
      ++p;
    }
    const char* const exp_begin = p;
    std::int64_t e = 0;
    while (p != end && static_cast<unsigned>(static_cast<unsigned char>(*p) - '0') < 10) {
      if (e < 100000) {
        e = e * 10 + (*p - '0');
      }
      ++p;
    }
    if (p == exp_begin) {
      return nullptr;
    }
    exponent += exp_negative ? -e : e;
  }
  if (digits <= 19 && w <= (std::uint64_t{1} << 53) && exponent >= -22 && exponent <= 22) {
    double d = static_cast<double>(w);
    d = exponent < 0 ? d / powers[-exponent] : d * powers[exponent];
    value = negative ? -d : d;
    return p;
  }
  const auto [ptr, ec] = std::from_chars(number, p, value, std::chars_format::general);
  if (ec != std::errc() || ptr != p || !std::isfinite(value)) {
    return nullptr;
  }
  return p;
}

// scan_any_number for what a force log mostly holds, [+-]? d{1,7} ('.' d{1,7})? without an
// exponent, with 18 bytes of input or more left: two eight-byte loads, no loop, and at most 14
// digits, so always Clinger's exact case, the double scan_any_number gives too. Anything else
// goes to scan_any_number.
[[gnu::always_inline]] inline const char* scan_number(const char* p, const char* const end, double& value) {
  static constexpr double powers[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7};
  static constexpr std::uint64_t int_powers[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000};
  const char* const start = p;
  if (end - p < 18) {
    return scan_any_number(start, end, value);
  }
  const bool negative = *p == '-';
  p += negative || *p == '+' ? 1 : 0;
  std::uint64_t t = 0;
  const unsigned int_digits = leading_digits(load8(p), t);
  if (int_digits == 0 || int_digits == 8) {
    return scan_any_number(start, end, value);
  }
  std::uint64_t w = digits_value(t, int_digits);
  p += int_digits;
  unsigned frac_digits = 0;
  if (*p == '.') {
    frac_digits = leading_digits(load8(p + 1), t);
    if (frac_digits == 0 || frac_digits == 8) {
      return scan_any_number(start, end, value);
    }
    w = w * int_powers[frac_digits] + digits_value(t, frac_digits);
    p += 1 + frac_digits;
  }
  if (*p == 'e' || *p == 'E') {
    return scan_any_number(start, end, value);
  }
  const double d = static_cast<double>(w) / powers[frac_digits];
  value = negative ? -d : d;
  return p;
}

// The digits of a field of at most eight bytes, [p, field_end), with eight bytes readable at p:
// true when the field is digits only and not empty (its value in `w`), as read_digits would
// find, in one eight-byte check.
[[gnu::always_inline]] inline bool scan_field_digits(const char* const p, const char* const field_end,
                                                     std::uint64_t& w) {
  const auto bytes = static_cast<unsigned>(field_end - p);
  std::uint64_t t = 0;
  if (bytes == 0 || leading_digits(load8(p), t) < bytes) {
    return false;
  }
  w = digits_value(t, bytes);
  return true;
}

// scan_number for a field whose bounds are already known (the separator masks gave them): true
// when the number fills [p, field_end) exactly, as `scan_number(p, end, value) == field_end`
// would say, with the same value bit for bit. The usual field, [+-]? with at most nine bytes of
// digits and one '.', is checked and converted as one eight-byte word: the digits after the '.'
// are moved down one byte onto it, so one digit check and one conversion serve the whole number
// instead of one for each side. Anything else goes to scan_number.
[[gnu::always_inline]] inline bool scan_field_number(const char* const p, const char* const field_end,
                                                     const char* const end, double& value) {
  static constexpr double powers[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7};
  static constexpr std::uint64_t ascii_zeros = 0x3030303030303030;
  const bool negative = *p == '-';
  const char* const digits = p + (negative || *p == '+' ? 1 : 0);
  const auto length = field_end - digits;  // the digits and the '.'
  if (end - p < 18 || length <= 0 || length > 9) {
    return scan_number(p, end, value) == field_end;
  }
  const auto bytes = static_cast<unsigned>(length);
  std::uint64_t t = 0;
  const unsigned before_dot = leading_digits(load8(digits), t);
  if (before_dot >= bytes) {  // a whole number of at most eight digits
    const auto d = static_cast<double>(digits_value(t, bytes));
    value = negative ? -d : d;
    return true;
  }
  if (before_dot == 0 || digits[before_dot] != '.' || before_dot + 1 == bytes) {
    return scan_number(p, end, value) == field_end;
  }
  // Bytes [0, before_dot) from the first word, the rest from the word one byte on, past the '.'.
  const std::uint64_t low = (std::uint64_t{1} << (8 * before_dot)) - 1;
  const std::uint64_t merged = (t & low) | ((load8(digits + 1) ^ ascii_zeros) & ~low);
  const unsigned count = bytes - 1;  // 2 to 8 digits
  const std::uint64_t in_number = count == 8 ? ~std::uint64_t{0} : (std::uint64_t{1} << (8 * count)) - 1;
  const std::uint64_t non_digits = (merged | (merged + 0x0606060606060606)) & 0xF0F0F0F0F0F0F0F0;
  if ((non_digits & in_number) != 0) {
    return scan_number(p, end, value) == field_end;
  }
  // Clinger's exact case, as in scan_number: at most eight digits, divided by 10^1 to 10^7.
  const double d = static_cast<double>(digits_value(merged, count)) / powers[count - before_dot];
  value = negative ? -d : d;
  return true;
}

// Appends the shortest round-trip text of `value` to `out`.
inline void append_shortest(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

inline std::string shortest(double value) {
  std::string out;
  append_shortest(out, value);
  return out;
}

}  // namespace rheo::forcelog::detail
