// The spin-up of a bed entering a faster rate (docs/dem.md, "Spin-up"), on a 600-grain strip of the
// paper's grains (about 17 diameters high, kappa 1000) sheared at 100 then 800 1/s, each rate
// recorded over 3 strain after 0.1. With the wall alone driving and no second record, the bed is
// still taking up momentum over the whole record: the bottom wall's mean shear stress exceeds the
// lid's by 25 % and 37 % (seeds 1 and 2, SE 5 %), and the point says it is not balanced. With the
// rescale (and records taken again if needed: here none was) the walls agree within their noise
// (+5 +- 3 % and +3 +- 4 %) and the point is balanced.
#include <catch2/catch.hpp>
#include <cmath>

#include "sim/material.hpp"
#include "sim/shear_cell.hpp"

using namespace rheo::sim;

namespace {

SimulationConfig strip(std::uint64_t seed) {
  SimulationConfig c;
  c.material.density_kg_m3 = 1550;
  c.material.shear_modulus_Pa = 5.09e9;
  c.material.poisson = 0.2;
  c.material.friction = 0.5;
  c.material.rolling_friction = 0;
  c.material.rolling_model = "none";
  c.material.local_damping = 0;
  c.material.restitution = 0.5;
  c.cell.particles = 600;
  c.cell.strip_length_mm = 6.0;
  c.cell.min_layer_diameters = 10;
  c.cell.normal_stress_Pa = 8000;
  c.numerics.stiffness_scale = stiffness_scale_for_kappa(c.material, 1000, c.cell.normal_stress_Pa);
  c.numerics.max_overlap_fraction = 0.1;
  c.numerics.seed = seed;
  c.protocol.settle_time_s = 0.002;
  c.protocol.compaction_time_s = 0.002;
  c.protocol.transient_strain = 0.1;
  c.protocol.max_strain = 3.1;
  c.protocol.steady_tolerance = 1e-12;  // never steady: every record runs its full 3 strain
  return c;
}

RatePoint fast_point(const SimulationConfig& c) {
  validate(c, "spin_up_test");
  ShearCell cell(c, "spin_up_test");
  cell.settle();
  cell.compact();
  cell.shear(100);
  return cell.shear(800);
}

}  // namespace

TEST_CASE("a bed left to the wall at a rate jump is still spinning up and says so, and rescaled it is not",
          "[sim][spin-up]") {
  for (const std::uint64_t seed : {1, 2}) {
    INFO("seed " << seed);
    auto c = strip(seed);
    c.protocol.spin_up = "none";
    c.protocol.max_spin_up_strain = 0;
    const RatePoint wall_alone = fast_point(c);
    INFO("wall alone: imbalance " << wall_alone.wall_shear_imbalance << " +- " << wall_alone.wall_shear_imbalance_se);
    CHECK(wall_alone.wall_shear_imbalance > 0.15);  // the bottom pushes, the bed accelerates
    CHECK(wall_alone.wall_shear_imbalance > 3 * wall_alone.wall_shear_imbalance_se);
    CHECK_FALSE(wall_alone.momentum_balanced);
    CHECK(wall_alone.transient_strain == Approx(0.1).epsilon(0.01));

    const RatePoint spun_up = fast_point(strip(seed));  // the defaults: rescale, records again
    INFO("spun up: imbalance " << spun_up.wall_shear_imbalance << " +- " << spun_up.wall_shear_imbalance_se << " after "
                               << spun_up.transient_strain << " strain dropped");
    CHECK(spun_up.momentum_balanced);
    CHECK(std::abs(spun_up.wall_shear_imbalance) < 0.10);
    CHECK(spun_up.transient_strain >= 0.1 * 0.99);
  }
}
