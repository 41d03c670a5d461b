#include "sweep/space_filling.hpp"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/sobol.hpp>
#include <boost/random/uniform_01.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace rheo::sweep {

std::vector<std::vector<double>> sobol_points(int dimensions, int count, std::uint64_t skip) {
  if (dimensions < 1 || count < 0) throw std::invalid_argument("sobol_points: expected dimensions >= 1 and count >= 0");
  boost::random::sobol engine(static_cast<std::size_t>(dimensions));
  engine.seed(skip);
  std::vector<std::vector<double>> points(static_cast<std::size_t>(count), std::vector<double>(dimensions));
  // The engine gives 64-bit integers; / 2^64 maps them onto [0, 1).
  for (auto& point : points)
    for (auto& x : point) x = std::ldexp(static_cast<double>(engine()), -64);
  return points;
}

std::vector<std::vector<double>> latin_hypercube(int dimensions, int count, std::uint64_t seed) {
  if (dimensions < 1 || count < 0)
    throw std::invalid_argument("latin_hypercube: expected dimensions >= 1 and count >= 0");
  boost::random::mt19937_64 engine(seed);
  boost::random::uniform_01<double> unit;
  std::vector<std::vector<double>> points(static_cast<std::size_t>(count), std::vector<double>(dimensions));
  std::vector<int> slice(static_cast<std::size_t>(count));
  for (int j = 0; j < dimensions; ++j) {
    std::iota(slice.begin(), slice.end(), 0);
    // Fisher-Yates with boost's uniform integers (std::shuffle's algorithm is unspecified).
    for (int i = count - 1; i > 0; --i) {
      boost::random::uniform_int_distribution<int> pick(0, i);
      std::swap(slice[static_cast<std::size_t>(i)], slice[static_cast<std::size_t>(pick(engine))]);
    }
    for (int k = 0; k < count; ++k)
      points[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)] =
          (slice[static_cast<std::size_t>(k)] + unit(engine)) / count;
  }
  return points;
}

}  // namespace rheo::sweep
