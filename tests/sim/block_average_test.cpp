// The blocking estimator of the standard error of a mean (sim/block_average.hpp) on series whose
// answer is known: white noise (SE = sigma / sqrt(n)) and an AR(1) process x_{t+1} = phi x_t + e_t,
// whose mean has SE^2 = sigma_x^2 / n * (1 + phi) / (1 - phi) for n >> 1/(1 - phi) (sigma_x^2 =
// s_e^2 / (1 - phi^2); e.g. Flyvbjerg & Petersen 1989, or any text on AR(1)). Over many seeds the
// true mean (0) must lie within +-1.96 SE in about 95 % of the series, and the SE must be right
// on average; the naive SE of a correlated series fails the same check.
#include "sim/block_average.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

using rheo::sim::block_average;
using rheo::sim::BlockAverage;

namespace {

// A stationary AR(1) series: x_0 from the stationary distribution, unit innovations.
std::vector<double> ar1(double phi, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> e(0.0, 1.0);
  std::vector<double> x(n);
  x[0] = e(rng) / std::sqrt(1 - phi * phi);
  for (std::size_t t = 1; t < n; ++t) x[t] = phi * x[t - 1] + e(rng);
  return x;
}

struct Coverage {
  double covered = 0;        // fraction of seeds with |mean| <= 1.96 se
  double naive_covered = 0;  // the same with the SE of uncorrelated samples (level 0)
  double mean_se_ratio = 0;  // mean over seeds of se / true se
  double plateau = 0;        // fraction of seeds where the criterion held
  double mean_blocks = 0;
};

Coverage coverage(double phi, std::size_t n, int seeds) {
  const double sigma2 = 1 / (1 - phi * phi);
  const double true_se = std::sqrt(sigma2 / static_cast<double>(n) * (1 + phi) / (1 - phi));
  Coverage c;
  for (int s = 0; s < seeds; ++s) {
    const BlockAverage b = block_average(ar1(phi, n, 1000 + static_cast<std::uint64_t>(s)));
    c.covered += std::abs(b.mean) <= 1.96 * b.se ? 1 : 0;
    c.naive_covered += std::abs(b.mean) <= 1.96 * b.levels.front().se ? 1 : 0;
    c.mean_se_ratio += b.se / true_se;
    c.plateau += b.plateau ? 1 : 0;
    c.mean_blocks += static_cast<double>(b.blocks);
  }
  c.covered /= seeds;
  c.naive_covered /= seeds;
  c.mean_se_ratio /= seeds;
  c.plateau /= seeds;
  c.mean_blocks /= seeds;
  return c;
}

}  // namespace

TEST_CASE("sim blocking: white noise has SE sigma/sqrt(n) and 95 % coverage", "[sim][blocking]") {
  const Coverage c = coverage(0.0, 4096, 1000);
  INFO("coverage " << c.covered << ", se/true " << c.mean_se_ratio << ", blocks " << c.mean_blocks);
  // 1000 seeds: the binomial sd of a 95 % coverage is 0.7 %.
  CHECK(c.covered > 0.93);
  CHECK(c.covered < 0.97);
  CHECK(c.mean_se_ratio == Approx(1.0).margin(0.03));
  CHECK(c.plateau == 1.0);
  CHECK(c.mean_blocks >= 16);
}

TEST_CASE("sim blocking: AR(1) phi = 0.9 has SE^2 sigma^2/n (1+phi)/(1-phi) and 95 % coverage", "[sim][blocking]") {
  const Coverage c = coverage(0.9, 16384, 2000);
  INFO("coverage " << c.covered << ", naive " << c.naive_covered << ", se/true " << c.mean_se_ratio << ", blocks "
                   << c.mean_blocks << ", plateau " << c.plateau);
  // 2000 seeds (binomial sd 0.5 %). Expected a little under 95 %: the chosen blocks keep a bias
  // ~ n_corr / B of the variance (se/true 0.975 here) and ~60 blocks make the ratio Student-t.
  CHECK(c.covered > 0.915);
  CHECK(c.covered < 0.97);
  CHECK(c.mean_se_ratio == Approx(1.0).margin(0.05));
  CHECK(c.plateau > 0.95);
  CHECK(c.mean_blocks >= 16);
  // Without blocking the SE is sqrt(19) times too small: coverage 2 Phi(1.96/4.36) - 1 = 35 %.
  CHECK(c.naive_covered < 0.45);
}

TEST_CASE("sim blocking: AR(1) phi = 0.5 on a short series of 1024", "[sim][blocking]") {
  const Coverage c = coverage(0.5, 1024, 1000);
  INFO("coverage " << c.covered << ", se/true " << c.mean_se_ratio << ", blocks " << c.mean_blocks);
  CHECK(c.covered > 0.92);
  CHECK(c.covered < 0.97);
  CHECK(c.mean_se_ratio == Approx(1.0).margin(0.06));
}

TEST_CASE("sim blocking: a series too short for its correlation says so", "[sim][blocking]") {
  // phi = 0.99 (n_corr ~ 200) over 400 samples: no level with 16 blocks is past the correlation.
  const BlockAverage b = block_average(ar1(0.99, 400, 7));
  CHECK_FALSE(b.plateau);
  CHECK(b.blocks >= 16);
  CHECK(b.block_size == 16);  // the largest block size that keeps 16 blocks of 400 samples (25)
  CHECK(b.se < 0.5 * std::sqrt(1 / (1 - 0.99 * 0.99) / 400.0 * 199));  // far below the true SE
  const BlockAverage ten = block_average(ar1(0.99, 400, 7), 10);
  CHECK(ten.block_size == 32);
  // The guard for --target-se: the larger of the chosen level's SE and the one below it.
  const BlockAverage g = block_average(ar1(0.9, 4096, 3));
  REQUIRE(g.block_size > 1);
  double below = 0;
  for (const auto& level : g.levels)
    if (2 * level.block_size == g.block_size) below = level.se;
  CHECK(g.se_guarded() == std::max(g.se, below));
  const BlockAverage tiny = block_average({1.0});
  CHECK(std::isnan(tiny.se));
  CHECK(tiny.blocks == 0);
  const BlockAverage constant = block_average(std::vector<double>(64, 2.5));
  CHECK(constant.mean == 2.5);
  CHECK(constant.se == 0);
}

TEST_CASE("sim blocking: the SE of a ratio of means by linearisation", "[sim][blocking]") {
  // With a constant denominator c the ratio's SE is exactly the numerator's SE / c.
  const auto noise = ar1(0.8, 8192, 11);
  std::vector<double> tau(noise.size()), sigma(noise.size(), 8000.0);
  for (std::size_t k = 0; k < tau.size(); ++k) tau[k] = 2400 + 100 * noise[k];
  const BlockAverage r = rheo::sim::block_average_ratio(tau, sigma);
  const BlockAverage t = block_average(tau);
  CHECK(r.mean == Approx(t.mean / 8000).epsilon(1e-12));
  CHECK(r.se == Approx(t.se / 8000).epsilon(1e-9));
  CHECK(r.blocks == t.blocks);
  // Over seeds, with a fluctuating denominator: the true R is 0.3 and is covered ~95 % of the time.
  int covered = 0;
  const int seeds = 500;
  for (int s = 0; s < seeds; ++s) {
    const auto a = ar1(0.8, 4096, 5000 + static_cast<std::uint64_t>(s));
    const auto b = ar1(0.8, 4096, 9000 + static_cast<std::uint64_t>(s));
    std::vector<double> num(a.size()), den(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      den[k] = 8000 + 400 * b[k];
      num[k] = 0.3 * den[k] + 100 * a[k];
    }
    const BlockAverage q = rheo::sim::block_average_ratio(num, den);
    covered += std::abs(q.mean - 0.3) <= 1.96 * q.se ? 1 : 0;
  }
  INFO("ratio coverage " << covered / double(seeds));
  CHECK(covered / double(seeds) > 0.91);
  CHECK(covered / double(seeds) < 0.98);
}
