#pragma once
// Sample statistics for repetitions and groups: mean, SD, Student-t confidence intervals, and the
// one-way ANOVA the paper uses to compare moisture levels (it reports p < 0.01).
#include <optional>
#include <span>
#include <vector>

namespace rheo::reduction {

struct Summary {
  std::size_t n = 0;
  double mean = 0;
  double sd = 0;                    // sample SD (n − 1); 0 when n == 1
  std::optional<double> ci95_half;  // t_{0.975, n−1} · sd / √n; none when n < 2
};

Summary summarize(std::span<const double> values);
// What summarize gives without the confidence interval (whose t quantile was a tenth of the
// reduction's time where only the mean and SD are used): n, mean, sd, bit for bit the same.
Summary mean_and_sd(std::span<const double> values);

// Two-sided 95 % Student-t quantile t_{0.975, dof}.
double student_t_975(double degrees_of_freedom);

struct AnovaResult {
  std::size_t groups = 0;
  std::size_t observations = 0;
  double F = 0;
  double p_value = 1;
  double df_between = 0;
  double df_within = 0;
};

// One-way ANOVA across groups. None when it is undefined (fewer than two groups with data, or no
// degrees of freedom within groups).
std::optional<AnovaResult> one_way_anova(const std::vector<std::vector<double>>& groups);

}  // namespace rheo::reduction
