// The spin-up check of a record (sim/momentum_balance.hpp) on cases whose answer is known. The bed's
// momentum P over a record of duration T is given as samples; the check's SE must be
// sqrt(2) sd(P about its trend) / (A T), computed here by hand, and its verdict must follow from it:
// a bed still accelerating (a difference of 5 % of tau, far beyond the noise) is not balanced; a
// spun-up bed, a significant difference below the tolerance, and a large difference drowned in
// noise are; a steady trend in P (an accelerating bed) does not count as noise.
#include "sim/momentum_balance.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

using rheo::sim::check_momentum_balance;

namespace {
constexpr double lid_tau_Pa = 2000, tolerance = 0.02;  // the protocol's default tolerance
constexpr double area_m2 = 5e-6, record_s = 1e-3;

// P_k = p0 + trend * k + white noise of the given SD, n samples.
std::vector<double> momentum(double trend, double sd, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> e(0.0, sd);
  std::vector<double> p(n);
  for (std::size_t k = 0; k < n; ++k) p[k] = 5e-5 + trend * static_cast<double>(k) + e(rng);
  return p;
}

// The SD of the residuals about the least-squares line, by the textbook formulas.
double residual_sd(const std::vector<double>& p) {
  const double n = static_cast<double>(p.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double x = static_cast<double>(k);
    sx += x, sy += p[k], sxx += x * x, sxy += x * p[k];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), icept = (sy - slope * sx) / n;
  double ss = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double r = p[k] - icept - slope * static_cast<double>(k);
    ss += r * r;
  }
  return std::sqrt(ss / (n - 2));
}
}  // namespace

TEST_CASE("the SE is sqrt(2) sd(P about its line) / (A T)") {
  const auto p = momentum(0, 1e-9, 600, 1);
  const auto b = check_momentum_balance(0, p, area_m2, record_s, lid_tau_Pa, tolerance);
  CHECK(b.se_Pa == Approx(std::sqrt(2.0) * residual_sd(p) / (area_m2 * record_s)).epsilon(1e-9));
  CHECK(b.se_Pa == Approx(std::sqrt(2.0) * 1e-9 / 5e-9).epsilon(0.1));  // 0.28 Pa
  CHECK(b.balanced);
}

TEST_CASE("a bed still accelerating (walls 5 % of tau apart, far beyond the noise) is not balanced") {
  // 100 Pa over A T = 5e-9 m^2 s is a momentum gain of 5e-7 kg m/s over the record.
  const auto p = momentum(5e-7 / 599, 1e-9, 600, 2);
  const auto b = check_momentum_balance(100, p, area_m2, record_s, lid_tau_Pa, tolerance);
  CHECK_FALSE(b.balanced);
  CHECK(b.mean_Pa == 100);
  // The trend is not noise: the SE stays that of the 1e-9 scatter.
  CHECK(b.se_Pa == Approx(std::sqrt(2.0) * 1e-9 / 5e-9).epsilon(0.1));
}

TEST_CASE("a significant difference below the tolerance (1.5 % of tau) is balanced") {
  const auto b =
      check_momentum_balance(30, momentum(1.5e-7 / 599, 1e-9, 600, 3), area_m2, record_s, lid_tau_Pa, tolerance);
  CHECK(30 > 3 * b.se_Pa);  // significant ...
  CHECK(b.balanced);        // ... but small
}

TEST_CASE("a 10 % difference that the noise cannot tell from zero is balanced") {
  // sd(P) = 5e-7: SE = sqrt(2) 5e-7 / 5e-9 = 141 Pa, against a difference of 200 Pa.
  const auto b = check_momentum_balance(200, momentum(0, 5e-7, 600, 4), area_m2, record_s, lid_tau_Pa, tolerance);
  CHECK(b.se_Pa > 200.0 / 3);
  CHECK(b.balanced);
}

TEST_CASE("fewer than three momentum samples: nothing to judge, balanced") {
  CHECK(check_momentum_balance(500, {}, area_m2, record_s, lid_tau_Pa, tolerance).balanced);
  CHECK(check_momentum_balance(500, {1e-5, 2e-5}, area_m2, record_s, lid_tau_Pa, tolerance).balanced);
}
