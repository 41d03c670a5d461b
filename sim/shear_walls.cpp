#include "sim/shear_walls.hpp"

namespace rheo::sim {

std::vector<std::size_t> grains_of_role(const Particles& p, Role role) {
  std::vector<std::size_t> grains;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.role[i] == role) grains.push_back(i);
  return grains;
}

Vec2 force_sum_N(const Particles& p, const std::vector<std::size_t>& grains) {
  Vec2 sum;
  for (const auto i : grains) {
    sum.x += p.fx_N[i];
    sum.y += p.fy_N[i];
  }
  return sum;
}

void SlidingWall::drift(Particles& p, double dt) {
  for (const auto i : grains_) {
    p.vx_m_s[i] = velocity_x_m_s_;
    p.x_m[i] += dt * velocity_x_m_s_;
  }
}

void LidServo::drift(Particles& p, double dt) {
  if (!free_ || grains_.empty()) return;
  // Newton's law for the rigid lid: m dv/dt = F_contact,y - load.
  velocity_m_s_ += 0.5 * dt * (force_sum_N(p, grains_).y - load_N_) / mass_kg_;
  for (const auto i : grains_) {
    p.y_m[i] += dt * velocity_m_s_;
    p.vy_m_s[i] = velocity_m_s_;
  }
}

void LidServo::kick(Particles& p, double dt) {
  if (!free_ || grains_.empty()) {
    velocity_m_s_ = 0;
    return;
  }
  velocity_m_s_ += 0.5 * dt * (force_sum_N(p, grains_).y - load_N_) / mass_kg_;
  for (const auto i : grains_) p.vy_m_s[i] = velocity_m_s_;
}

}  // namespace rheo::sim
