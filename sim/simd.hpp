#pragma once
// The instruction set the DEM's fused contact kernel runs with (DemSystem::paper_law_forces; the
// kernel is compiled for each and one is picked when a DemSystem is made). Every level computes
// the same bits: the kernel's arithmetic is IEEE additions, multiplications, divisions and square
// roots, exact in any vector width, and sim/ is compiled with -ffp-contract=off, so no level fuses
// a multiply and an add where another does not. A wider level only does more contacts per
// instruction.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rheo::sim {

enum class Simd : std::uint8_t {
  automatic,  // the widest the CPU offers
  baseline,   // what the build targets (SSE2 on x86-64)
  avx2,
  avx512,  // AVX-512F
};

std::string to_string(Simd simd);
// "auto" (or "automatic"), "baseline", "avx2", "avx512"; nullopt for anything else.
std::optional<Simd> parse_simd(std::string_view name);
// Whether this CPU and this build can run the kernel at `simd` (automatic and baseline: always).
bool simd_supported(Simd simd);
// The widest level simd_supported allows.
Simd widest_simd();

}  // namespace rheo::sim
