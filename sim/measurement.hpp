#pragma once
// What is measured on the strip: the velocity profile across the gap and the shear band it
// shows, the solid fraction of the bulk, and the coordination number.
#include <vector>

#include "sim/dem_system.hpp"

namespace rheo::sim {

// Time-averaged x velocity of the flowing grains in layers one mean diameter thick, from the
// bottom wall's centre line up.
class VelocityProfile {
 public:
  VelocityProfile(double bottom_y_m, double layer_m, int layers)
      : bottom_y_m_(bottom_y_m),
        layer_m_(layer_m),
        sum_(static_cast<std::size_t>(layers), 0.0),
        count_(static_cast<std::size_t>(layers), 0.0) {}
  void add_snapshot(const Particles& p);
  std::vector<double> heights_m() const;       // layer centres above the bottom centre line
  std::vector<double> velocities_m_s() const;  // NaN where no grain was seen

 private:
  double bottom_y_m_, layer_m_;
  std::vector<double> sum_, count_;
};

// Shear band from a profile falling from the wall velocity V (bottom) to 0 (lid): the band is
// where the central 80 % of the drop happens, w = (y(0.1 V) - y(0.9 V)) / 0.8, so w equals the
// gap for a linear profile; the bulk shear rate is V / w.
struct ShearBand {
  double width_m = 0;
  double bulk_shear_rate_per_s = 0;
};
ShearBand shear_band(const std::vector<double>& heights_m, const std::vector<double>& velocities_m_s,
                     double wall_velocity_m_s, double layer_m);

// Area fraction of the flowing grains whose centres lie in [y_low, y_high] of a strip of
// length L (the centre rule: unbiased for a homogeneous layer).
double solid_fraction(const Particles& p, double length_m, double y_low_m, double y_high_m);

// Mean number of touching contacts per flowing grain (walls count as partners).
double coordination_number(const DemSystem& dem);

}  // namespace rheo::sim
