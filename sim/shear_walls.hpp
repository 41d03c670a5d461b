#pragma once
// The two walls of the shear test, as boundaries of the integrator: the bottom wall moved at a
// prescribed x velocity, and the lid, one rigid body free in y, held in x and in rotation, loaded
// downward (the servo of the rig's normal load, by Newton's law).
#include <cstddef>
#include <vector>

#include "sim/boundary_motion.hpp"
#include "sim/vec2.hpp"

namespace rheo::sim {

// The grains of one role, in increasing index order (the order their forces are summed in).
std::vector<std::size_t> grains_of_role(const Particles& particles, Role role);

// The sum of the forces on the grains (after an evaluation: the contact forces, as the walls'
// grains receive no particle part).
Vec2 force_sum_N(const Particles& particles, const std::vector<std::size_t>& grains);

class SlidingWall final : public BoundaryMotion {
 public:
  explicit SlidingWall(std::vector<std::size_t> grains) : grains_(std::move(grains)) {}
  void drift(Particles& particles, double dt) override;
  void set_velocity_x(double v_m_s) { velocity_x_m_s_ = v_m_s; }
  double velocity_x_m_s() const { return velocity_x_m_s_; }
  const std::vector<std::size_t>& grains() const { return grains_; }

 private:
  std::vector<std::size_t> grains_;
  double velocity_x_m_s_ = 0;
};

class LidServo final : public BoundaryMotion {
 public:
  LidServo(std::vector<std::size_t> grains, double mass_kg) : grains_(std::move(grains)), mass_kg_(mass_kg) {}
  // Velocity Verlet for the lid's y (Swope et al. 1982): half kick with the force of the last
  // evaluation, drift, and the second half kick with the new one. Held (velocity 0) until freed.
  void drift(Particles& particles, double dt) override;
  void kick(Particles& particles, double dt) override;
  void set_free(bool free) { free_ = free; }
  void set_load_N(double load_N) { load_N_ = load_N; }  // downward, sigma L t
  double velocity_m_s() const { return velocity_m_s_; }
  const std::vector<std::size_t>& grains() const { return grains_; }

 private:
  std::vector<std::size_t> grains_;
  double mass_kg_;
  bool free_ = false;
  double load_N_ = 0;
  double velocity_m_s_ = 0;
};

}  // namespace rheo::sim
