#pragma once
// A SYNTHETIC curve for the tests only (not a DEM result): τ/σ rising by 0.1 per decade of γ̇
// and a solid fraction falling slowly, at 8 kPa, over 1-1000 1/s. Stated so that every effect's
// expected direction can be worked out by hand.
#include <cmath>

#include "profile/rig_profile.hpp"
#include "prove/curve.hpp"

namespace rheo::prove::test {

inline BedCurve synthetic_test_curve() {
  BedCurve c;
  c.source = "synthetic test curve (tests/prove)";
  c.sigma_Pa = 8000;
  for (double g = 1; g <= 1000 * 1.0001; g *= std::sqrt(10.0))
    c.points.push_back({g, 0.30 + 0.1 * std::log10(g), 0.81 - 0.01 * std::log10(g)});
  return c;
}

inline profile::RigProfile test_rig() {
  return profile::load_profile(std::string(RHEO_SOURCE_DIR) + "/hw-profiles/opalinski-2016.toml");
}

}  // namespace rheo::prove::test
