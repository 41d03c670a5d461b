#include "sim/momentum_balance.hpp"

#include <cmath>
#include <cstddef>

namespace rheo::sim {

MomentumBalance check_momentum_balance(double mean_difference_Pa, const std::vector<double>& momentum_kg_m_s,
                                       double area_m2, double record_s, double lid_tau_Pa, double tolerance) {
  MomentumBalance b;
  b.mean_Pa = mean_difference_Pa;
  const std::size_t n = momentum_kg_m_s.size();
  if (n < 3 || !(area_m2 > 0) || !(record_s > 0)) return b;
  // Least-squares line through (k, P_k), k = 0..n-1; the residuals' SD with n - 2 degrees of freedom.
  const double nd = static_cast<double>(n), k_mean = (nd - 1) / 2;
  double p_mean = 0;
  for (const double p : momentum_kg_m_s) p_mean += p / nd;
  double skp = 0, skk = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double dk = static_cast<double>(k) - k_mean;
    skp += dk * (momentum_kg_m_s[k] - p_mean);
    skk += dk * dk;
  }
  const double slope = skp / skk;
  double ss = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = momentum_kg_m_s[k] - p_mean - slope * (static_cast<double>(k) - k_mean);
    ss += r * r;
  }
  const double sd = std::sqrt(ss / (nd - 2));
  b.se_Pa = std::sqrt(2.0) * sd / (area_m2 * record_s);
  b.balanced =
      !(std::abs(mean_difference_Pa) > 3 * b.se_Pa && std::abs(mean_difference_Pa) > tolerance * std::abs(lid_tau_Pa));
  return b;
}

}  // namespace rheo::sim
