// The unit-cube designs: Sobol points checked against the sequence's known first points, the
// Latin hypercube against its defining property (one point in every slice of every dimension).
#include "sweep/space_filling.hpp"

#include <catch2/catch.hpp>
#include <set>

using namespace rheo::sweep;

TEST_CASE("sobol_points gives the Sobol sequence's first points, and skip starts further along") {
  // In two dimensions the sequence (Gray-code order, origin left out) begins
  // (1/2, 1/2), (3/4, 1/4), (1/4, 3/4), (3/8, 3/8), (7/8, 7/8): exact binary fractions.
  const auto p = sobol_points(2, 5, 0);
  REQUIRE(p.size() == 5);
  const double expected[5][2] = {{0.5, 0.5}, {0.75, 0.25}, {0.25, 0.75}, {0.375, 0.375}, {0.875, 0.875}};
  for (int k = 0; k < 5; ++k) {
    CHECK(p[k][0] == expected[k][0]);
    CHECK(p[k][1] == expected[k][1]);
  }
  const auto skipped = sobol_points(2, 2, 3);
  CHECK(skipped[0] == p[3]);
  CHECK(skipped[1] == p[4]);
  // The first 2^m points of the sequence put one point in each of 2^m equal slices of every axis;
  // boost leaves out the first, the origin, so the next 15 fill every slice but the lowest.
  const auto many = sobol_points(3, 15, 0);
  for (int j = 0; j < 3; ++j) {
    std::set<int> slices;
    for (const auto& point : many) slices.insert(static_cast<int>(point[j] * 16));
    CHECK(slices.size() == 15);
    CHECK(slices.count(0) == 0);
  }
}

TEST_CASE("latin_hypercube puts one point in every slice of every dimension, the same for the same seed") {
  const int n = 37;
  const auto a = latin_hypercube(3, n, 7);
  REQUIRE(a.size() == static_cast<std::size_t>(n));
  for (int j = 0; j < 3; ++j) {
    std::set<int> slices;
    for (const auto& point : a) {
      CHECK(point[j] >= 0.0);
      CHECK(point[j] < 1.0);
      slices.insert(static_cast<int>(point[j] * n));
    }
    CHECK(slices.size() == static_cast<std::size_t>(n));
  }
  CHECK(latin_hypercube(3, n, 7) == a);
  CHECK(latin_hypercube(3, n, 8) != a);
  // The dimensions are permuted independently: not the same order in every column.
  bool columns_differ = false;
  for (const auto& point : a) columns_differ |= static_cast<int>(point[0] * n) != static_cast<int>(point[1] * n);
  CHECK(columns_differ);
}
