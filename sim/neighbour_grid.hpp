#pragma once
// Neighbour search by linked cells (Allen & Tildesley, Computer Simulation of Liquids, 5.3.2),
// periodic in x: lists every pair closer than r_i + r_j + range + skin, with i < j, sorted.
// Pairs of two non-flowing grains (wall with wall) are left out.
#include <cstdint>
#include <vector>

#include "sim/particles.hpp"

namespace rheo::sim {

struct Box {
  double length_x_m = 0;  // period in x when periodic_x
  bool periodic_x = true;
};

struct PairIndex {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
};

class NeighbourGrid {
 public:
  // `reach_m` is added to r_i + r_j: the skin plus the longest range of the contact law.
  void build(const Particles& particles, const Box& box, double reach_m, std::vector<PairIndex>& pairs);
  int cells_x() const { return nx_; }
  int cells_y() const { return ny_; }

 private:
  int nx_ = 0, ny_ = 0;
  std::vector<int> head_, next_;
  std::vector<std::uint32_t> candidates_;
};

}  // namespace rheo::sim
