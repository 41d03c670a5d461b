#pragma once
// The least-squares straight line through evenly spaced samples y_0 .. y_{n-1} (abscissa the
// index), as the analyses that take a trend off a series need it: the mean, the slope per sample
// and the residual sum of squares about the line. Used by the spectral check of a visit
// (reduction/visits.cpp) and by the DEM's momentum-balance noise (sim/momentum_balance.cpp).
#include <cstddef>
#include <span>

namespace rheo {

struct LineFit {
  double mean = 0;         // of the samples (the line's value at the middle index)
  double slope = 0;        // per sample
  double residual_ss = 0;  // sum of squared residuals about the line
};

// n >= 2 (for n < 2 the slope is 0 and the residuals are the samples' deviations from the mean).
inline LineFit fit_line_to_index(std::span<const double> y) {
  LineFit f;
  const std::size_t n = y.size();
  if (n == 0) return f;
  const double nd = static_cast<double>(n), mx = 0.5 * (nd - 1);
  for (const double v : y) f.mean += v;
  f.mean /= nd;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = static_cast<double>(i) - mx;
    sxy += dx * (y[i] - f.mean);
    sxx += dx * dx;
  }
  f.slope = sxx > 0 ? sxy / sxx : 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = y[i] - f.mean - f.slope * (static_cast<double>(i) - mx);
    f.residual_ss += e * e;
  }
  return f;
}

}  // namespace rheo
