#pragma once
// Grains the integrator does not move itself (walls, a lid) are moved by a BoundaryMotion: the
// integrator calls it where it moves its own grains in the velocity Verlet step, so that the
// shear test's walls (sim/shear_walls.hpp) or any other driven boundary are not its concern.
#include <memory>

#include "sim/particles.hpp"

namespace rheo::sim {

class BoundaryMotion {
 public:
  virtual ~BoundaryMotion() = default;
  // After the flowing grains' half kick and drift, before the forces are evaluated: move the
  // grains by one step dt. The forces in `particles` are still those of the last evaluation.
  virtual void drift(Particles& particles, double dt) = 0;
  // After the forces at the new positions (contact forces and particle parts): the second half
  // kick, if the boundary has one.
  virtual void kick(Particles& /*particles*/, double /*dt*/) {}
};
using BoundaryMotionPtr = std::unique_ptr<BoundaryMotion>;

}  // namespace rheo::sim
