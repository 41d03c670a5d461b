#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "diagnose/candidate.hpp"
#include "diagnose/model.hpp"

using namespace rheo::diagnose;

namespace {

// Six visits in two fills at 10, 30 and 100 1/s, on a two-point curve (0.30 at 10, 0.36 at 100).
VisitColumns six_visits() {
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
  return v;
}

SimulatedCurve two_points(double se10, double se100) {
  SimulatedCurve c;
  c.source = "c";
  c.sigma_Pa = 8000;
  c.points = {{10, 0.30, se10, 0}, {100, 0.36, se100, 0}};
  return c;
}

// The curve at 30 1/s, linear in log rate: 0.30 + 0.06 log(3)/log(10); its weight on the 100 point.
const double w30 = std::log(3.0) / std::log(10.0);
const double s30 = 0.30 + 0.06 * w30;

struct Dense {
  double loglik, chi2, level, slope;
};

// The GLS by brute force on a dense 6×6 covariance S: the level and slope solved from the normal
// equations with the slope's prior, the Gaussian log-likelihood by a hand Cholesky.
Dense dense_gls(const VisitColumns& v, const double (&S)[6][6]) {
  const double s[6] = {0.30, s30, 0.36, 0.30, s30, 0.36};
  double L[6][6] = {};
  double logdet = 0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j <= i; ++j) {
      double sum = S[i][j];
      for (int k = 0; k < j; ++k) sum -= L[i][k] * L[j][k];
      L[i][j] = i == j ? std::sqrt(sum) : sum / L[j][j];
    }
  for (int i = 0; i < 6; ++i) logdet += 2 * std::log(L[i][i]);
  auto whiten = [&](const double* x, double* out) {  // L⁻¹ x
    for (int i = 0; i < 6; ++i) {
      double sum = x[i];
      for (int k = 0; k < i; ++k) sum -= L[i][k] * out[k];
      out[i] = sum / L[i][i];
    }
  };
  const double ones[6] = {1, 1, 1, 1, 1, 1};
  double y[6], a[6], b[6], wy[6];
  for (int i = 0; i < 6; ++i) y[i] = v.ratio[i];
  whiten(ones, a);
  whiten(s, b);
  whiten(y, wy);
  const double prior_w = 1 / (calibration_slope_prior_sd * calibration_slope_prior_sd);
  double aa = 0, ab = 0, bb = prior_w, ay = 0, by = prior_w;
  for (int i = 0; i < 6; ++i) {
    aa += a[i] * a[i];
    ab += a[i] * b[i];
    bb += b[i] * b[i];
    ay += a[i] * wy[i];
    by += b[i] * wy[i];
  }
  const double det = aa * bb - ab * ab;
  const double level = (bb * ay - ab * by) / det, slope = (aa * by - ab * ay) / det;
  double quad = 0;
  for (int i = 0; i < 6; ++i) quad += std::pow(wy[i] - level * a[i] - slope * b[i], 2);
  const double prior = prior_w * (slope - 1) * (slope - 1);
  return {-0.5 * (quad + logdet + 6 * std::log(2 * std::numbers::pi)) - 0.5 * prior, quad, level, slope};
}

}  // namespace

TEST_CASE("the fill-blocked GLS likelihood equals the dense multivariate normal", "[diagnose][model]") {
  // Σ = D + τ² Z Zᵀ with σ_r = 0.01 and τ_f = 0.02.
  const auto v = six_visits();
  const Baseline b({two_points(0, 0)}, {0}, v);
  const Model m(v, b);
  Prediction p;
  p.reset(6);
  const auto fit = m.fit(p, Noise{0.01, 0.02}, std::vector<char>(6, 1));
  double S[6][6];
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      S[i][j] = (i == j ? v.ratio_se[i] * v.ratio_se[i] + 1e-4 : 0) + (v.fill[i] == v.fill[j] ? 4e-4 : 0);
  const auto dense = dense_gls(v, S);
  CHECK(fit.loglik == Approx(dense.loglik).epsilon(1e-10));
  CHECK(fit.chi2 == Approx(dense.chi2).epsilon(1e-9));
  CHECK(fit.level[0] == Approx(dense.level).epsilon(1e-9));
  CHECK(fit.slope == Approx(dense.slope).epsilon(1e-9));
}

TEST_CASE("with the curve's SEs, each simulated point's error is shared by the visits that read it",
          "[diagnose][model]") {
  // Σ = D + τ² Z Zᵀ + Λ diag(se²) Λᵀ, Λ the interpolation weights: the visits at 10 1/s read the
  // first point, those at 100 the second, those at 30 both, (1 − w) and w with w = log 3/log 10.
  const auto v = six_visits();
  const double se[2] = {0.010, 0.015};
  const Baseline b({two_points(se[0], se[1])}, {0}, v);
  const Model m(v, b);
  Prediction p;
  p.reset(6);
  const auto fit = m.fit(p, Noise{0.01, 0.02}, std::vector<char>(6, 1));
  const double load[6][2] = {{1, 0}, {1 - w30, w30}, {0, 1}, {1, 0}, {1 - w30, w30}, {0, 1}};
  double S[6][6];
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      S[i][j] = (i == j ? v.ratio_se[i] * v.ratio_se[i] + 1e-4 : 0) + (v.fill[i] == v.fill[j] ? 4e-4 : 0) +
                load[i][0] * load[j][0] * se[0] * se[0] + load[i][1] * load[j][1] * se[1] * se[1];
  const auto dense = dense_gls(v, S);
  CHECK(fit.loglik == Approx(dense.loglik).epsilon(1e-10));
  CHECK(fit.chi2 == Approx(dense.chi2).epsilon(1e-9));
  CHECK(fit.level[0] == Approx(dense.level).epsilon(1e-9));
  CHECK(fit.slope == Approx(dense.slope).epsilon(1e-9));
}

TEST_CASE("a slipping drive's bed is as high as the curve's packing at the rate it really turns", "[diagnose][model]") {
  // δ_i = L_f / φ_sim(γ̇_i · speed_factor_i) (B10; C11): heights made exactly so at half the
  // recorded speed are fitted exactly with speed_factor 0.5, and not at the recorded speed.
  auto v = six_visits();
  SimulatedCurve c = two_points(0, 0);
  c.points[0].solid_fraction = 0.80;  // at 10 1/s
  c.points[1].solid_fraction = 0.70;  // at 100 1/s, linear in log γ̇ between
  const auto phi_at = [](double g) { return g <= 10 ? 0.80 : 0.80 - 0.10 * std::log10(g / 10); };
  const double level[2] = {2.4, 2.5};
  for (std::size_t i = 0; i < 6; ++i) {
    v.delta_mm.push_back(level[v.fill[i]] / phi_at(0.5 * v.gamma_dot_per_s[i]));
    v.delta_se_mm.push_back(0.001);
  }
  const Baseline b({c}, {0}, v);
  const Model m(v, b);
  REQUIRE(m.fits_heights());
  Prediction slipped, recorded;
  slipped.reset(6);
  recorded.reset(6);
  slipped.speed_factor.assign(6, 0.5);
  const std::vector<char> all(6, 1);
  const Noise noise{0.01, 0.005};
  const auto at_true_speed = m.fit(slipped, noise, all);
  const auto at_recorded_speed = m.fit(recorded, noise, all);
  for (std::size_t i = 0; i < 6; ++i) CHECK(at_true_speed.height_fitted[i] == Approx(v.delta_mm[i]).epsilon(1e-12));
  // At the recorded speed the packing at 100 1/s is 0.70, not 0.73: the fill's 100 1/s visit is
  // off by ~4 % of its height.
  CHECK(std::abs(at_recorded_speed.height_fitted[2] - v.delta_mm[2]) > 0.01 * v.delta_mm[2]);
  // (σ_δ is fitted to the recorded-speed heights, so the misfit there is partly taken as scatter.)
  CHECK(at_true_speed.loglik_height > at_recorded_speed.loglik_height);
}

TEST_CASE("viscous lubrication's power of J is its rise at the fastest visit times (J/J_max)^p", "[diagnose][model]") {
  // Δ_i = Δ_max ((γ̇_i/σ_i) / max_k(γ̇_k/σ_k))^p (Boyer's √J-led excess, catalogue A2), by hand.
  auto v = six_visits();
  v.sigma_Pa = {8000, 8000, 8000, 16000, 16000, 16000};
  const Baseline b({two_points(0, 0)}, {0}, v);
  const auto* lubrication = find_candidate("bridge_lubrication");
  REQUIRE(lubrication != nullptr);
  const auto variants = lubrication->variants(v);
  REQUIRE(variants.size() == 3);
  REQUIRE(variants[2].parameters.size() == 2);
  CHECK(variants[2].parameters[1].name == "J_exponent");
  Prediction p;
  p.reset(6);
  const double theta[2] = {0.02, 0.5};
  lubrication->apply(v, b, 2, theta, p);
  const double j_max = 100.0 / 8000;
  for (std::size_t i = 0; i < 6; ++i)
    CHECK(p.delta[i] == Approx(0.02 * std::sqrt(v.gamma_dot_per_s[i] / v.sigma_Pa[i] / j_max)).epsilon(1e-12));
  CHECK(p.delta[2] == Approx(0.02).epsilon(1e-12));                   // the fastest visit
  CHECK(p.delta[5] == Approx(0.02 * std::sqrt(0.5)).epsilon(1e-12));  // twice the load, half the J
}
