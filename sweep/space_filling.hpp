#pragma once
// Space-filling designs in the unit cube [0, 1)^d, which a sweep scales to its parameter ranges.
#include <cstdint>
#include <vector>

namespace rheo::sweep {

// Points `skip` .. skip + count - 1 of the Sobol sequence in `dimensions` dimensions
// (boost::random::sobol, Joe & Kuo direction numbers; its first point is the centre 0.5...).
// Row k is point k.
std::vector<std::vector<double>> sobol_points(int dimensions, int count, std::uint64_t skip);

// A Latin hypercube (McKay, Beckman & Conover 1979): in every dimension each of the `count`
// equal slices of [0, 1) holds exactly one point, at a uniform random place inside it; the slices
// are matched across dimensions by random permutations. The same seed gives the same design on
// every platform (boost::random's distributions, unlike std's, are fixed algorithms).
std::vector<std::vector<double>> latin_hypercube(int dimensions, int count, std::uint64_t seed);

}  // namespace rheo::sweep
