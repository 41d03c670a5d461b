#include "sim/block_average.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rheo::sim {

BlockAverage block_average(const std::vector<double>& series, std::size_t min_blocks) {
  BlockAverage r;
  r.samples = series.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (series.empty()) {
    r.mean = r.se = nan;
    return r;
  }
  double sum = 0;
  for (const double v : series) sum += v;
  r.mean = sum / static_cast<double>(series.size());
  r.se = nan;
  // Flyvbjerg & Petersen: each level halves the previous one by averaging neighbouring pairs;
  // an odd last value is dropped, as in their transformation.
  std::vector<double> x = series;
  std::size_t block_size = 1;
  while (x.size() >= 2) {
    const auto m = static_cast<double>(x.size());
    double mean = 0;
    for (const double v : x) mean += v;
    mean /= m;
    double ss = 0;
    for (const double v : x) ss += (v - mean) * (v - mean);
    r.levels.push_back({block_size, x.size(), std::sqrt(ss / (m - 1) / m)});
    const std::size_t half = x.size() / 2;
    for (std::size_t k = 0; k < half; ++k) x[k] = 0.5 * (x[2 * k] + x[2 * k + 1]);
    x.resize(half);
    block_size *= 2;
  }
  if (r.levels.empty()) return r;
  const double se_first = r.levels.front().se;
  const double n = static_cast<double>(series.size());
  const BlockLevel* chosen = nullptr;
  for (const auto& level : r.levels) {
    if (level.blocks < min_blocks) break;
    chosen = &level;  // the largest block size with enough blocks, unless the criterion holds
    const double b = static_cast<double>(level.block_size);
    const double ratio = se_first > 0 ? level.se / se_first : 1.0;
    // Lee et al. (2011) Eq. 14 with n_corr = (SE(B)/SE(1))^2.
    if (b * b * b > 2 * n * ratio * ratio * ratio * ratio) {
      r.plateau = true;
      break;
    }
  }
  if (!chosen) chosen = &r.levels.front();  // fewer than min_blocks samples: the naive SE
  r.se = chosen->se;
  r.block_size = chosen->block_size;
  r.blocks = chosen->blocks;
  return r;
}

double BlockAverage::se_guarded() const {
  double se_max = se;
  for (std::size_t k = 1; k < levels.size(); ++k)
    if (levels[k].block_size == block_size) se_max = std::max(se_max, levels[k - 1].se);
  return se_max;
}

BlockAverage block_average_ratio(const std::vector<double>& num, const std::vector<double>& den,
                                 std::size_t min_blocks) {
  const std::size_t n = std::min(num.size(), den.size());
  double sum_num = 0, sum_den = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sum_num += num[k];
    sum_den += den[k];
  }
  const double ratio = sum_num / sum_den;
  const double den_mean = sum_den / static_cast<double>(n);
  std::vector<double> z(n);
  for (std::size_t k = 0; k < n; ++k) z[k] = (num[k] - ratio * den[k]) / den_mean;
  BlockAverage r = block_average(z, min_blocks);
  r.mean = ratio;
  return r;
}

}  // namespace rheo::sim
