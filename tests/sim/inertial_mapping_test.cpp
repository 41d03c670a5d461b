// The diagnosis predicts a recording at σ_n from a curve simulated at σ_sim by matching the
// inertial number, γ̇ ↦ γ̇ √(σ_sim/σ_n) (GDR MiDi 2004; diagnose/baseline.hpp). Checked here on
// the DEM itself: the 160-grain strip at 300 1/s and 2 kPa against
// 300·√2 1/s at 4 kPa (the same I ≈ 0.05, where τ/σ still rises with I), κ = 2000 at both (the
// mapping is for rigid grains; κ held, the only group left is I, up to gravity). Four seeds each;
// the means must agree within 2.5 standard errors of their difference. Label slow: ~4 s of CPU (600 1/s at κ = 1000
// blew up on this small strip).
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "sim/shear_cell.hpp"

using namespace rheo::sim;

namespace {

struct Pooled {
  double mean = 0, se = 0;
};

Pooled tau_over_sigma(double sigma_Pa, double rate_per_s) {
  SimulationConfig c;
  c.cell.particles = 160;
  c.cell.strip_length_mm = 2.0;
  c.cell.min_layer_diameters = 10;
  c.cell.normal_stress_Pa = sigma_Pa;
  c.numerics.stiffness_scale = stiffness_scale_for_kappa(c.material, 2000, c.cell.normal_stress_Pa);
  c.protocol.settle_time_s = 0.001;
  c.protocol.compaction_time_s = 0.001;
  c.protocol.transient_strain = 0.3;
  c.protocol.sample_strain = 0.01;
  c.protocol.max_strain = 4;
  c.protocol.target_se = 0.04;
  std::vector<double> r;
  for (const std::uint64_t seed : {1, 2, 3, 5}) {
    c.numerics.seed = seed;
    ShearCell cell(c);
    cell.settle();
    cell.compact();
    r.push_back(cell.shear(rate_per_s).ratio);
  }
  double m = 0, ss = 0;
  for (const double x : r) m += x / static_cast<double>(r.size());
  for (const double x : r) ss += (x - m) * (x - m);
  return {m, std::sqrt(ss / static_cast<double>(r.size() - 1) / static_cast<double>(r.size()))};
}

}  // namespace

TEST_CASE("sim: a curve at 2 kPa predicts 4 kPa at the same inertial number", "[sim][inertial-number]") {
  const double rate_low_sigma = 300;
  const Pooled at_2kPa = tau_over_sigma(2000, rate_low_sigma);
  // γ̇ √(σ_n/σ_sim): the rate at 4 kPa with the inertial number of 600 1/s at 2 kPa (GDR MiDi 2004).
  const Pooled mapped = tau_over_sigma(4000, rate_low_sigma * std::sqrt(2.0));
  const double se = std::hypot(at_2kPa.se, mapped.se);
  INFO("tau/sigma at 2 kPa, 300 1/s: " << at_2kPa.mean << " ± " << at_2kPa.se << "; at 4 kPa, 424 1/s: " << mapped.mean
                                       << " ± " << mapped.se);
  CHECK(std::abs(at_2kPa.mean - mapped.mean) < 2.5 * se);
  CHECK(se < 0.03);  // the comparison must be able to fail: a 10 % miss would show
}
