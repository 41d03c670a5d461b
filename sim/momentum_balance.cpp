#include "sim/momentum_balance.hpp"

#include <cmath>
#include <cstddef>

#include "core/line_fit.hpp"

namespace rheo::sim {

MomentumBalance check_momentum_balance(double mean_difference_Pa, const std::vector<double>& momentum_kg_m_s,
                                       double area_m2, double record_s, double lid_tau_Pa, double tolerance) {
  MomentumBalance b;
  b.mean_Pa = mean_difference_Pa;
  const std::size_t n = momentum_kg_m_s.size();
  if (n < 3 || !(area_m2 > 0) || !(record_s > 0)) return b;
  // The residuals about the least-squares line through (k, P_k), with n - 2 degrees of freedom.
  const LineFit line = fit_line_to_index(momentum_kg_m_s);
  const double nd = static_cast<double>(n), ss = line.residual_ss;
  const double sd = std::sqrt(ss / (nd - 2));
  b.se_Pa = std::sqrt(2.0) * sd / (area_m2 * record_s);
  b.balanced =
      !(std::abs(mean_difference_Pa) > 3 * b.se_Pa && std::abs(mean_difference_Pa) > tolerance * std::abs(lid_tau_Pa));
  return b;
}

}  // namespace rheo::sim
