#include "reduction/statistics.hpp"

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <numeric>

namespace rheo::reduction {

double student_t_975(double degrees_of_freedom) {
  return boost::math::quantile(boost::math::students_t(degrees_of_freedom), 0.975);
}

Summary mean_and_sd(std::span<const double> values) {
  Summary s;
  s.n = values.size();
  if (s.n == 0) return s;
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(s.n);
  if (s.n < 2) return s;
  double ss = 0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
  return s;
}

Summary summarize(std::span<const double> values) {
  Summary s = mean_and_sd(values);
  if (s.n < 2) return s;
  s.ci95_half = student_t_975(static_cast<double>(s.n - 1)) * s.sd / std::sqrt(static_cast<double>(s.n));
  return s;
}

std::optional<AnovaResult> one_way_anova(const std::vector<std::vector<double>>& groups) {
  AnovaResult r;
  double grand_sum = 0;
  for (const auto& g : groups) {
    if (g.empty()) continue;
    ++r.groups;
    r.observations += g.size();
    grand_sum += std::accumulate(g.begin(), g.end(), 0.0);
  }
  if (r.groups < 2 || r.observations <= r.groups) return std::nullopt;
  const double grand_mean = grand_sum / static_cast<double>(r.observations);
  double ss_between = 0, ss_within = 0;
  for (const auto& g : groups) {
    if (g.empty()) continue;
    const double m = std::accumulate(g.begin(), g.end(), 0.0) / static_cast<double>(g.size());
    ss_between += static_cast<double>(g.size()) * (m - grand_mean) * (m - grand_mean);
    for (double v : g) ss_within += (v - m) * (v - m);
  }
  r.df_between = static_cast<double>(r.groups - 1);
  r.df_within = static_cast<double>(r.observations - r.groups);
  const double ms_between = ss_between / r.df_between, ms_within = ss_within / r.df_within;
  if (ms_within == 0) {
    r.F = ms_between > 0 ? INFINITY : 0;
    r.p_value = ms_between > 0 ? 0.0 : 1.0;
    return r;
  }
  r.F = ms_between / ms_within;
  r.p_value = boost::math::cdf(boost::math::complement(boost::math::fisher_f(r.df_between, r.df_within), r.F));
  return r;
}

}  // namespace rheo::reduction
