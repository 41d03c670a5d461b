// Stiffness scaling for speed: inside the stated range (kappa >= 1000, the rigid limit) the curve
// does not move; far outside it (kappa = 100) the run leaves the physics (the blow-up check stops
// it). A small strip, three seeds per stiffness; every run is bit-reproducible, so this test is not
// flaky: it fails only if the physics changes.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "sim/shear_cell.hpp"

using namespace rheo::sim;

namespace {

struct Mean {
  double ratio = 0, solid_fraction = 0;
};

SimulationConfig strip(double kappa, std::uint64_t seed) {
  SimulationConfig c;
  c.cell.particles = 300;
  c.cell.strip_length_mm = 3.0;
  c.cell.min_layer_diameters = 10;
  c.numerics.seed = seed;
  c.numerics.force = kappa < c.numerics.kappa_min;
  c.numerics.stiffness_scale = stiffness_scale_for_kappa(c.material, kappa, c.cell.normal_stress_Pa);
  c.protocol.transient_strain = 0.2;
  c.protocol.max_strain = 1.0;
  c.protocol.steady_tolerance = 1e-12;  // the same strain for every run
  return c;
}

Mean run(double kappa, const std::vector<double>& rates) {
  Mean m;
  double n = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    ShearCell cell(strip(kappa, seed));
    cell.settle();
    cell.compact();
    for (const double rate : rates) {
      const RatePoint p = cell.shear(rate);
      m.ratio += p.ratio;
      m.solid_fraction += p.solid_fraction;
      n += 1;
    }
  }
  m.ratio /= n;
  m.solid_fraction /= n;
  std::printf("kappa %6.0f: tau/sigma %.4f, solid fraction %.4f\n", kappa, m.ratio, m.solid_fraction);
  return m;
}

}  // namespace

TEST_CASE("the curve is insensitive to the stiffness scaling inside kappa >= 1000", "[sim][stiffness]") {
  const std::vector<double> rates = {100};
  const Mean soft = run(1000, rates), stiff = run(4000, rates);
  // Tolerances: 0.03 in tau/sigma (10 %) and 0.015 in solid fraction, about twice the standard
  // error of a three-seed mean on this 300-grain strip.
  CHECK(std::abs(soft.ratio - stiff.ratio) <= 0.03);
  CHECK(std::abs(soft.solid_fraction - stiff.solid_fraction) <= 0.015);
  CHECK_THROWS_AS(run(100, rates), BlowUp);
}
