// The linked-cell search lists exactly the pairs a brute-force search finds, across the period.
#include "sim/neighbour_grid.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <set>

using namespace rheo::sim;

TEST_CASE("linked cells find every pair within reach, periodic in x", "[sim][neighbours]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(0, 5e-3), y(0, 2e-3), r(0.08e-3, 0.1e-3);
  Particles p;
  for (int k = 0; k < 600; ++k) p.add(x(rng), y(rng), r(rng), 1500, 1e-4, k % 10 == 0 ? Role::bottom_wall : Role::flow);
  const Box box{5e-3, true};
  const double reach = 0.02e-3;
  NeighbourGrid grid;
  std::vector<PairIndex> pairs;
  grid.build(p, box, reach, pairs);
  std::set<std::pair<std::uint32_t, std::uint32_t>> found;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    found.insert({pairs[k].i, pairs[k].j});
    if (k > 0) CHECK((pairs[k - 1].i < pairs[k].i || (pairs[k - 1].i == pairs[k].i && pairs[k - 1].j < pairs[k].j)));
  }
  std::set<std::pair<std::uint32_t, std::uint32_t>> expected;
  bool across_period = false;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      if (p.role[i] != Role::flow && p.role[j] != Role::flow) continue;
      double dx = p.x_m[i] - p.x_m[j];
      dx -= box.length_x_m * std::round(dx / box.length_x_m);
      const double dy = p.y_m[i] - p.y_m[j];
      const double cut = p.radius_m[i] + p.radius_m[j] + reach;
      if (dx * dx + dy * dy < cut * cut) {
        expected.insert({i, j});
        if (std::abs(p.x_m[i] - p.x_m[j]) > box.length_x_m / 2) across_period = true;
      }
    }
  CHECK(across_period);
  CHECK(found.size() == pairs.size());
  CHECK(found == expected);
  CHECK(grid.cells_x() >= 3);
}
