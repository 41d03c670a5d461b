#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "diagnose/model.hpp"

using namespace rheo::diagnose;

TEST_CASE("the fill-blocked GLS likelihood equals the dense multivariate normal", "[diagnose][model]") {
  // Six visits in two fills, hand-built covariance Σ = D + τ² Z Zᵀ, compared with a dense evaluation.
  VisitColumns v;
  v.ratio = {0.31, 0.33, 0.36, 0.30, 0.34, 0.37};
  v.ratio_se = {0.002, 0.003, 0.002, 0.004, 0.002, 0.003};
  v.gamma_dot_per_s = {10, 30, 100, 10, 30, 100};
  v.sigma_Pa.assign(6, 8000);
  v.log.assign(6, 0);
  v.fill = {0, 0, 0, 1, 1, 1};
  v.fills = 2;
  v.logs = 1;
  v.setpoint_rpm = {10, 30, 100, 10, 30, 100};
  v.log_sources = {"a.csv"};
  SimulatedCurve c;
  c.source = "c";
  c.sigma_Pa = 8000;
  c.points = {{10, 0.30, 0, 0}, {100, 0.36, 0, 0}};
  const Baseline b({c}, {0}, v);
  const Model m(v, b);
  Prediction p;
  p.reset(6);
  const Noise noise{0.01, 0.02};
  const auto fit = m.fit(p, noise, std::vector<char>(6, 1));
  // Dense: residual with the fitted a, b; log N + the slope prior.
  // The curve at 30 1/s, linear in log rate: 0.30 + 0.06 log(3)/log(10).
  const double s30 = 0.30 + 0.06 * std::log(3.0) / std::log(10.0);
  const double s[6] = {0.30, s30, 0.36, 0.30, s30, 0.36};
  double S[6][6];
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      S[i][j] = (i == j ? v.ratio_se[i] * v.ratio_se[i] + 1e-4 : 0) + (v.fill[i] == v.fill[j] ? 4e-4 : 0);
  // Cholesky by hand (6x6).
  double L[6][6] = {};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j <= i; ++j) {
      double sum = S[i][j];
      for (int k = 0; k < j; ++k) sum -= L[i][k] * L[j][k];
      L[i][j] = i == j ? std::sqrt(sum) : sum / L[j][j];
    }
  double r[6], y[6], logdet = 0;
  for (int i = 0; i < 6; ++i) r[i] = v.ratio[i] - fit.level[0] - fit.slope * s[i];
  for (int i = 0; i < 6; ++i) {
    double sum = r[i];
    for (int k = 0; k < i; ++k) sum -= L[i][k] * y[k];
    y[i] = sum / L[i][i];
    logdet += 2 * std::log(L[i][i]);
  }
  double quad = 0;
  for (double e : y) quad += e * e;
  const double prior = std::pow((fit.slope - 1) / calibration_slope_prior_sd, 2);
  const double expected = -0.5 * (quad + logdet + 6 * std::log(2 * std::numbers::pi)) - 0.5 * prior;
  CHECK(fit.loglik == Approx(expected).epsilon(1e-10));
  CHECK(fit.chi2 == Approx(quad).epsilon(1e-9));
}
