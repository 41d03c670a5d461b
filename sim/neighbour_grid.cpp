#include "sim/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rheo::sim {

void NeighbourGrid::build(const Particles& p, const Box& box, double reach_m, std::vector<PairIndex>& pairs) {
  pairs.clear();
  const std::size_t n = p.size();
  if (n < 2) return;
  double r_max = 0, x_min = p.x_m[0], x_max = p.x_m[0], y_min = p.y_m[0], y_max = p.y_m[0];
  for (std::size_t k = 0; k < n; ++k) {
    r_max = std::max(r_max, p.radius_m[k]);
    x_min = std::min(x_min, p.x_m[k]);
    x_max = std::max(x_max, p.x_m[k]);
    y_min = std::min(y_min, p.y_m[k]);
    y_max = std::max(y_max, p.y_m[k]);
  }
  const double cell = 2 * r_max + reach_m;
  double origin_x = x_min;
  double span_x = x_max - x_min;
  if (box.periodic_x) {
    origin_x = 0;
    span_x = box.length_x_m;
    nx_ = static_cast<int>(std::floor(box.length_x_m / cell));
    if (nx_ < 3) throw std::invalid_argument("neighbour grid: periodic strip shorter than three cells");
  } else {
    nx_ = std::max(1, static_cast<int>(std::floor(span_x / cell)) + 1);
  }
  ny_ = std::max(1, static_cast<int>(std::floor((y_max - y_min) / cell)) + 1);
  const double cell_x = box.periodic_x ? box.length_x_m / nx_ : cell;
  head_.assign(static_cast<std::size_t>(nx_) * ny_, -1);
  next_.assign(n, -1);
  auto cell_of = [&](std::size_t k) {
    int cx = static_cast<int>(std::floor((p.x_m[k] - origin_x) / cell_x));
    if (box.periodic_x) cx = ((cx % nx_) + nx_) % nx_;
    cx = std::clamp(cx, 0, nx_ - 1);
    const int cy = std::clamp(static_cast<int>(std::floor((p.y_m[k] - y_min) / cell)), 0, ny_ - 1);
    return cy * nx_ + cx;
  };
  std::vector<int> cell_index(n);
  // Insert in reverse so that each cell's chain runs in increasing particle order.
  for (std::size_t k = n; k-- > 0;) {
    const int c = cell_of(k);
    cell_index[k] = c;
    next_[k] = head_[static_cast<std::size_t>(c)];
    head_[static_cast<std::size_t>(c)] = static_cast<int>(k);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int c = cell_index[i];
    const int cx = c % nx_, cy = c / nx_;
    candidates_.clear();
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = cy + dy;
      if (y < 0 || y >= ny_) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        int x = cx + dx;
        if (box.periodic_x)
          x = (x + nx_) % nx_;
        else if (x < 0 || x >= nx_)
          continue;
        // NOLINTNEXTLINE(bugprone-misplaced-widening-cast): a cell index, below nx_ * ny_, fits an int.
        for (int k = head_[static_cast<std::size_t>(y * nx_ + x)]; k >= 0; k = next_[static_cast<std::size_t>(k)]) {
          const auto j = static_cast<std::size_t>(k);
          if (j <= i) continue;
          if (p.role[i] != Role::flow && p.role[j] != Role::flow) continue;
          double ddx = p.x_m[i] - p.x_m[j];
          if (box.periodic_x) ddx -= box.length_x_m * std::round(ddx / box.length_x_m);
          const double ddy = p.y_m[i] - p.y_m[j];
          const double cut = p.radius_m[i] + p.radius_m[j] + reach_m;
          if (ddx * ddx + ddy * ddy < cut * cut) candidates_.push_back(static_cast<std::uint32_t>(j));
        }
      }
    }
    std::sort(candidates_.begin(), candidates_.end());
    candidates_.erase(std::unique(candidates_.begin(), candidates_.end()), candidates_.end());
    for (const auto j : candidates_) pairs.push_back({static_cast<std::uint32_t>(i), j});
  }
}

}  // namespace rheo::sim
