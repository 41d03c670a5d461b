// Eqs. 1-4 of Opalinski et al. (2016) against values computed by hand (30-digit arithmetic, see
// the comments) on both bundled rigs.
#include <catch2/catch.hpp>

#include "profile/rig_profile.hpp"
#include "reduction/equations.hpp"

using namespace rheo;
using Catch::Matchers::WithinRel;

namespace {
profile::Geometry opalinski_geometry() { return {51.0, 44.0, 95.0, 9.0, 175.0, 15.83}; }
profile::Geometry wide() { return {75.0, 55.0, 130.0, 15.0, 250.0, 22.4}; }
}  // namespace

TEST_CASE("annulus area is pi (Ro^2 - Ri^2)") {
  CHECK_THAT(reduction::annulus_area_m2(opalinski_geometry()), WithinRel(0.00208915911463721250, 1e-12));
}

TEST_CASE("Eq. 1: compression adds the load-cell force to the plate weight") {
  reduction::NormalStressEquation used{};
  // (15.83 + 2.0 - 0.05) / 0.0020891591146372125 = 8510.6011674402979548
  CHECK_THAT(reduction::normal_stress_Pa(opalinski_geometry(), 2.0, 0.05, &used),
             WithinRel(8510.6011674402979548, 1e-9));
  CHECK(used == reduction::NormalStressEquation::eq1_compression);
  // Wide rig: (22.4 + 1.25 - (-0.1)) / (pi (0.075^2 - 0.055^2)) = 2907.6383834096263265
  CHECK_THAT(reduction::normal_stress_Pa(wide(), 1.25, -0.1, &used), WithinRel(2907.6383834096263265, 1e-9));
}

TEST_CASE("Eq. 2: tension takes the load-cell force off the plate weight") {
  reduction::NormalStressEquation used{};
  // (15.83 - 3.5 - 0.05) / 0.0020891591146372125 = 5877.9630110330066864
  CHECK_THAT(reduction::normal_stress_Pa(opalinski_geometry(), -3.5, 0.05, &used),
             WithinRel(5877.9630110330066864, 1e-9));
  CHECK(used == reduction::NormalStressEquation::eq2_tension);
}

TEST_CASE("Eq. 3: shear stress from the torque at the moment arm") {
  // 3 (4.2 - 0.35) 0.175 / (2 pi (0.051^3 - 0.044^3)) = 6777.1700070468630295
  CHECK_THAT(reduction::shear_stress_Pa(opalinski_geometry(), 4.2, 0.35), WithinRel(6777.1700070468630295, 1e-9));
  // 3 (3.0 - 0.5) 0.25 / (2 pi (0.075^3 - 0.055^3)) = 1167.9668035119520727
  CHECK_THAT(reduction::shear_stress_Pa(wide(), 3.0, 0.5), WithinRel(1167.9668035119520727, 1e-9));
}

TEST_CASE("Eq. 4: shear rate pi d n / delta with n in rev/s") {
  // pi 95 (120/60) / 3.2 = 186.53206380689397353
  CHECK_THAT(reduction::shear_rate_per_s(opalinski_geometry(), 120.0, 3.2), WithinRel(186.53206380689397353, 1e-9));
  // pi 130 (45/60) / 4.5 = 68.067840827778853500
  CHECK_THAT(reduction::shear_rate_per_s(wide(), 45.0, 4.5), WithinRel(68.067840827778853500, 1e-9));
  CHECK_THROWS_AS(reduction::shear_rate_per_s(opalinski_geometry(), 120.0, 0.0), std::domain_error);
}

TEST_CASE("cell_stresses chooses the equation by the sign of F_n") {
  reduction::CellReadings r{-3.5, 4.2, 0.05, 0.35, 3.2, 120.0};
  auto s = reduction::cell_stresses(opalinski_geometry(), r);
  CHECK(s.equation == reduction::NormalStressEquation::eq2_tension);
  CHECK_THAT(s.sigma_Pa, WithinRel(5877.9630110330066864, 1e-9));
  CHECK_THAT(s.tau_Pa, WithinRel(6777.1700070468630295, 1e-9));
  CHECK_THAT(s.gamma_dot_per_s, WithinRel(186.53206380689397353, 1e-9));
  r.Fn_N = 2.0;
  CHECK(reduction::cell_stresses(opalinski_geometry(), r).equation == reduction::NormalStressEquation::eq1_compression);
}
