#include "sim/simd.hpp"

namespace rheo::sim {

std::string to_string(Simd simd) {
  switch (simd) {
    case Simd::automatic:
      return "automatic";
    case Simd::baseline:
      return "baseline";
    case Simd::avx2:
      return "avx2";
    case Simd::avx512:
      return "avx512";
  }
  return "?";
}

std::optional<Simd> parse_simd(std::string_view name) {
  if (name == "auto" || name == "automatic") return Simd::automatic;
  if (name == "baseline") return Simd::baseline;
  if (name == "avx2") return Simd::avx2;
  if (name == "avx512") return Simd::avx512;
  return std::nullopt;
}

bool simd_supported(Simd simd) {
#if defined(__x86_64__)
  // The CPU's own answer (cpuid, as GCC's function multiversioning asks it).
  if (simd == Simd::avx2) return __builtin_cpu_supports("avx2") != 0;
  if (simd == Simd::avx512) return __builtin_cpu_supports("avx512f") != 0;
  return true;
#else
  return simd == Simd::automatic || simd == Simd::baseline;
#endif
}

Simd widest_simd() {
  if (simd_supported(Simd::avx512)) return Simd::avx512;
  if (simd_supported(Simd::avx2)) return Simd::avx2;
  return Simd::baseline;
}

}  // namespace rheo::sim
