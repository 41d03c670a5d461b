// The zero's movement between fills, from the fills' own tares at common speeds.
#include "diagnose/tares.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

namespace rheo::diagnose {
namespace {

// A shift between two fills is known to a few standard errors of its mean over the common speeds,
// and never taken as better than 0.002 N (a third of the 16-bit step of the paper rig's cell,
// which a tare's mean of noisy readings resolves, but not much better) [E].
constexpr double shift_se_floor_N = 0.002;
constexpr double shift_bound_se = 4;
// The bound covers a drift that is not steady (a zero also wanders): twice the fastest mean rate
// seen between two fills' tares.
constexpr double rate_bound_margin = 2;

struct Tare {
  double Ft_N = 0, t_s = 0;
};

}  // namespace

std::optional<ZeroShift> zero_shift_between_fills(const VisitColumns& v) {
  // (log, repetition) -> tare speed -> the tare as read; each tare once, however many visits used it.
  std::map<std::pair<int, int>, std::map<long, Tare>> fills;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i >= v.tare_own.size() || !v.tare_own[i]) continue;
    fills[{v.log[i], v.rep[i]}][std::lround(v.tare_lower_rpm[i] * 10)] = {v.tare_Ft_N[i], v.tare_t_s[i]};
  }
  ZeroShift out;
  for (auto a = fills.begin(); a != fills.end(); ++a) {
    const auto b = std::next(a);
    if (b == fills.end() || b->first.first != a->first.first) continue;  // consecutive fills of one log
    std::vector<double> shift, gap;
    for (const auto& [rpm, tare] : a->second) {
      const auto other = b->second.find(rpm);
      if (other == b->second.end()) continue;
      shift.push_back(other->second.Ft_N - tare.Ft_N);
      gap.push_back(other->second.t_s - tare.t_s);
    }
    if (shift.size() < 2) continue;
    const auto n = static_cast<double>(shift.size());
    double mean = 0, mean_gap = 0;
    for (std::size_t k = 0; k < shift.size(); ++k) mean += shift[k] / n, mean_gap += gap[k] / n;
    double ss = 0;
    for (double s : shift) ss += (s - mean) * (s - mean);
    const double se = std::max(shift_se_floor_N, std::sqrt(ss / (n - 1) / n));
    if (!(mean_gap > 60)) continue;
    const double bound = rate_bound_margin * (std::abs(mean) + shift_bound_se * se) / (mean_gap / 3600);
    out.rate_bound_N_per_h = std::max(out.rate_bound_N_per_h, bound);
    ++out.fill_pairs;
  }
  if (out.fill_pairs == 0) return std::nullopt;
  return out;
}

}  // namespace rheo::diagnose
