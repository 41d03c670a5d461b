#pragma once
// Numbers of a force log: read with std::from_chars, written with std::to_chars in the shortest
// form that reads back to the same double.
#include <charconv>
#include <cmath>
#include <cstdint>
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

// The reader's fast path. Reads a number that starts at `p` and matches
//   [+-]? digits ('.' digits)? ([eE] [+-]? digits)?
// stopping at the first byte after it, and returns that position; returns nullptr for anything
// else (blanks, an empty field, "1.", ".5", "nan", "0x1", a number outside the range of a
// double...), where the caller falls back to the checking path, parse_double, which gives the
// exact message. Whatever it accepts, parse_double accepts with the same value, bit for bit:
// up to 19 digits with a mantissa w <= 2^53 and a power of ten 10^k with |k| <= 22, w and 10^k
// are exact doubles and one IEEE multiplication or division rounds w * 10^k correctly (Clinger's
// fast path), which is what std::from_chars returns too; every other number goes to
// std::from_chars itself.
inline const char* scan_number(const char* p, const char* const end, double& value) {
  static constexpr double powers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const auto digit = [](char c) { return static_cast<unsigned>(static_cast<unsigned char>(c) - '0') < 10; };
  bool negative = false;
  if (p != end && (*p == '-' || *p == '+')) {
    negative = *p == '-';
    ++p;
  }
  const char* const number = negative ? p - 1 : p;  // what std::from_chars is given: no '+'
  std::uint64_t w = 0;
  const char* const int_begin = p;
  while (p != end && digit(*p)) {
    w = w * 10 + static_cast<unsigned>(*p - '0');
    ++p;
  }
  auto digits = p - int_begin;
  if (digits == 0) {
    return nullptr;
  }
  std::int64_t exponent = 0;
  if (p != end && *p == '.') {
    ++p;
    const char* const frac_begin = p;
    while (p != end && digit(*p)) {
      w = w * 10 + static_cast<unsigned>(*p - '0');
      ++p;
    }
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
    while (p != end && digit(*p)) {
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
