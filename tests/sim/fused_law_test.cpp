// The fused kernel of the paper's law (DemSystem::paper_law_forces) against the parts' own apply()
// (ContactLaw::evaluate, the path every other law takes): the same grains, the same steps, the same
// results bit for bit, with and without the paper's rolling rule (RollingSlipEq16), on one thread
// and on two, and with the kernel compiled for each instruction set this CPU runs (baseline, AVX2,
// AVX-512F: the levels it lacks are skipped and said so).
#include <bit>
#include <catch2/catch.hpp>
#include <cstdint>
#include <random>

#include "sim/contact_parts.hpp"
#include "sim/contact_registry.hpp"
#include "sim/dem_system.hpp"

using namespace rheo::sim;

namespace {

// A part that does nothing: appended to a law, it keeps the arithmetic and sends the step through
// ContactLaw::evaluate instead of the fused kernel.
class InertPart final : public ContactPart {
 public:
  std::string name() const override { return "test_inert"; }
  ContactStage stage() const override { return ContactStage::rolling; }
  void apply(const ContactGeometry&, ContactHistory&, ContactForce&) const override {}
};

// 196 grains on a jittered grid, pressed up to 3 % into their neighbours, moving and spinning at
// random, in a strip periodic in x (no walls, no gravity: only the law acts).
Particles pressed_grains() {
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> unit(-1, 1);
  Particles p;
  const double r = 1e-4, spacing = 1.99e-4;
  for (int row = 0; row < 14; ++row) {
    for (int column = 0; column < 14; ++column) {
      const double radius = r * (1 + 0.005 * unit(random));
      p.add(spacing * (column + 0.5) + 5e-7 * unit(random), spacing * (row + 0.5) + 5e-7 * unit(random), radius, 1550,
            2e-4, Role::flow);
      const auto k = p.size() - 1;
      p.vx_m_s[k] = 0.05 * unit(random);
      p.vy_m_s[k] = 0.05 * unit(random);
      p.spin_rad_s[k] = 200 * unit(random);
    }
  }
  return p;
}

struct Run {
  bool fused = false;
  Particles particles;
  std::vector<double> tangential, rolling;
};

Run run(double rolling_friction, bool through_parts, int threads, Simd simd = Simd::baseline) {
  Material m;
  m.shear_modulus_Pa = 1e8;
  m.rolling_friction = rolling_friction;
  m.rolling_model = "eq16";
  if (through_parts) m.extra_parts = {"test_inert"};
  DemOptions o;
  o.time_step_s = 2e-9;
  o.skin_m = 1e-5;
  o.threads = threads;
  o.simd = simd;
  DemSystem dem(pressed_grains(), Box{14 * 1.99e-4, true}, build_contact_law(m), o);
  for (int s = 0; s < 400; ++s) dem.step();
  Run out{dem.uses_fused_law(), dem.particles(), {}, {}};
  for (std::size_t k = 0; k < dem.pairs().size(); ++k) {
    out.tangential.push_back(dem.history(k).tangential_force_N);
    out.rolling.push_back(dem.history(k).rolling_moment_Nm);
  }
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k])) return false;
  return true;
}

void check_same(const Run& fused, const Run& parts) {
  CHECK(same_bits(fused.particles.x_m, parts.particles.x_m));
  CHECK(same_bits(fused.particles.y_m, parts.particles.y_m));
  CHECK(same_bits(fused.particles.vx_m_s, parts.particles.vx_m_s));
  CHECK(same_bits(fused.particles.vy_m_s, parts.particles.vy_m_s));
  CHECK(same_bits(fused.particles.spin_rad_s, parts.particles.spin_rad_s));
  CHECK(same_bits(fused.tangential, parts.tangential));
  CHECK(same_bits(fused.rolling, parts.rolling));
}

}  // namespace

TEST_CASE("the fused kernel gives the parts' results bit for bit, with the rolling rule of Eq. 16 and without",
          "[sim][contact]") {
  register_contact_part("test_inert", [](const Material&) { return std::make_unique<InertPart>(); });
  const int threads = GENERATE(1, 2);
  const Simd simd = GENERATE(Simd::baseline, Simd::avx2, Simd::avx512);
  INFO("threads " << threads << ", kernel for " << to_string(simd));
  if (!simd_supported(simd)) {
    WARN("this CPU lacks " << to_string(simd) << ": that kernel is not tested here");
    CHECK_THROWS_AS(run(0.3, false, threads, simd), std::invalid_argument);
    return;
  }
  for (const double rolling_friction : {0.0, 0.3}) {
    INFO("mu_rol " << rolling_friction);
    const Run fused = run(rolling_friction, false, threads, simd);
    const Run parts = run(rolling_friction, true, threads, simd);
    REQUIRE(fused.fused);
    REQUIRE_FALSE(parts.fused);
    check_same(fused, parts);
    // The rule acted: springs loaded, some at their slip limit, and the grains spin otherwise.
    std::size_t loaded = 0;
    for (const double moment : fused.rolling) loaded += moment != 0 ? 1 : 0;
    if (rolling_friction > 0) {
      CHECK(loaded > 100);
      CHECK_FALSE(same_bits(fused.particles.spin_rad_s, run(0.0, false, threads, simd).particles.spin_rad_s));
    } else {
      CHECK(loaded == 0);
    }
  }
}

TEST_CASE("the kernel picked for this CPU is its widest, and reports what it runs", "[sim][contact]") {
  DemOptions o;
  o.time_step_s = 1e-9;
  o.skin_m = 1e-6;
  const DemSystem dem(pressed_grains(), Box{14 * 1.99e-4, true}, build_contact_law(Material{}), o);
  const Simd widest =
      simd_supported(Simd::avx512) ? Simd::avx512 : (simd_supported(Simd::avx2) ? Simd::avx2 : Simd::baseline);
  CHECK(dem.simd() == widest);
  CHECK(simd_supported(Simd::baseline));
}

TEST_CASE("kernel levels read back by name, and a level that is not one is refused", "[sim][contact]") {
  for (const Simd s : {Simd::automatic, Simd::baseline, Simd::avx2, Simd::avx512}) CHECK(parse_simd(to_string(s)) == s);
  CHECK(parse_simd("auto") == Simd::automatic);
  CHECK_FALSE(parse_simd("avx9").has_value());
  CHECK_FALSE(parse_simd("").has_value());
}
