#include "diagnose/data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace rheo::diagnose {

std::vector<double> distinct(const std::vector<double>& v, double relative_tolerance) {
  std::vector<double> x;
  for (double d : v)
    if (std::isfinite(d)) x.push_back(d);
  std::sort(x.begin(), x.end());
  std::vector<double> out;
  for (double d : x) {
    if (out.empty() || std::abs(d - out.back()) > relative_tolerance * std::max(std::abs(d), std::abs(out.back())))
      out.push_back(d);
  }
  return out;
}

double relative_span(const std::vector<double>& v) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
  std::size_t n = 0;
  for (double d : v) {
    if (!std::isfinite(d)) continue;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    sum += d;
    ++n;
  }
  if (n == 0 || sum == 0) return 0;
  return (hi - lo) / std::abs(sum / static_cast<double>(n));
}

}  // namespace rheo::diagnose
