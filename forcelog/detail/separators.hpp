#pragma once
// Where the commas and line ends are in the next 64 bytes of a force log, as two bit masks (bit i
// for byte i), found sixteen bytes at a time with SSE2 where the compiler offers it.
//
// Why: a reader that finds each field's end by parsing the field before it makes every row one
// chain of dependent loads, field after field (about 25 cycles a field on the profile of 22 Dec
// 2026). With the separators known first, each field's start comes from the mask (one bit
// operation) and the fields of a row are converted side by side.
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rheo::forcelog::detail {

struct Separators {
  std::uint64_t commas = 0;
  std::uint64_t newlines = 0;
};

// `p` must have 64 readable bytes.
inline Separators separators64(const char* p) {
  Separators s;
#if defined(__SSE2__)
  const __m128i comma = _mm_set1_epi8(',');
  const __m128i newline = _mm_set1_epi8('\n');
  for (int i = 0; i < 4; ++i) {
    __m128i v;
    std::memcpy(&v, p + 16 * i, sizeof v);  // an unaligned load
    const auto c = static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, comma)));
    const auto n = static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, newline)));
    s.commas |= std::uint64_t{c} << (16 * i);
    s.newlines |= std::uint64_t{n} << (16 * i);
  }
#else
  for (int i = 0; i < 64; ++i) {
    s.commas |= std::uint64_t{p[i] == ','} << i;
    s.newlines |= std::uint64_t{p[i] == '\n'} << i;
  }
#endif
  return s;
}

}  // namespace rheo::forcelog::detail
