#pragma once
// The grains as arrays (structure of arrays: the force loop streams them).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rheo::sim {

// A flowing grain, a grain glued to the bottom wall (moved at the wall's velocity), a grain of
// the lid (one rigid body, servo-controlled in y), or a grain held fixed.
enum class Role : std::uint8_t { flow, bottom_wall, lid, fixed };

struct Particles {
  std::vector<double> x_m, y_m, vx_m_s, vy_m_s, spin_rad_s;
  std::vector<double> fx_N, fy_N, torque_Nm;
  std::vector<double> radius_m, mass_kg, inertia_kgm2;
  std::vector<Role> role;

  std::size_t size() const { return x_m.size(); }
  // A disk of thickness t: m = rho pi r^2 t, I = m r^2 / 2.
  std::size_t add(double x, double y, double radius, double density_kg_m3, double thickness_m, Role r);
  void set_mass(std::size_t i, double mass_kg);
};

}  // namespace rheo::sim
