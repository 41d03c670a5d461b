#include "sim/particles.hpp"

#include <cmath>

namespace rheo::sim {

std::size_t Particles::add(double x, double y, double radius, double density_kg_m3, double thickness_m, Role r) {
  x_m.push_back(x);
  y_m.push_back(y);
  vx_m_s.push_back(0);
  vy_m_s.push_back(0);
  spin_rad_s.push_back(0);
  fx_N.push_back(0);
  fy_N.push_back(0);
  torque_Nm.push_back(0);
  radius_m.push_back(radius);
  const double mass = density_kg_m3 * M_PI * radius * radius * thickness_m;
  mass_kg.push_back(mass);
  inertia_kgm2.push_back(0.5 * mass * radius * radius);
  role.push_back(r);
  return x_m.size() - 1;
}

void Particles::set_mass(std::size_t i, double mass_kg_value) {
  mass_kg[i] = mass_kg_value;
  inertia_kgm2[i] = 0.5 * mass_kg_value * radius_m[i] * radius_m[i];
}

}  // namespace rheo::sim
