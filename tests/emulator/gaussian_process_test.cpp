// The Gaussian process against cases with known answers: interpolation of noise-free points, the
// marginal likelihood's gradient against finite differences, the closed-form leave-one-out against
// a refit without the point, the nugget found from scatter of known size, and the coverage of its
// 95 % bands on held-out points of a smooth function.
#include "emulator/gaussian_process.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

using rheo::emulator::FitOptions;
using rheo::emulator::GaussianProcess;

namespace {

double smooth(double a, double b) { return std::sin(3 * a) + 0.5 * b * b; }

GaussianProcess noisy_2d(int n, double noise_sd, double known_sd, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd x(n, 2);
  Eigen::VectorXd y(n), var(n);
  for (int i = 0; i < n; ++i) {
    x(i, 0) = u(rng);
    x(i, 1) = u(rng);
    y[i] = smooth(x(i, 0), x(i, 1)) + noise_sd * g(rng);
    var[i] = known_sd * known_sd;
  }
  return GaussianProcess(x, y, var);
}

}  // namespace

TEST_CASE("a process through noise-free points interpolates them and is sure there", "[emulator]") {
  Eigen::MatrixXd x(8, 1);
  Eigen::VectorXd y(8), var = Eigen::VectorXd::Zero(8);
  for (int i = 0; i < 8; ++i) {
    x(i, 0) = i / 7.0;
    y[i] = std::sin(6 * x(i, 0));
  }
  GaussianProcess gp(x, y, var);
  FitOptions o;
  o.fit_nugget = false;
  gp.fit(o);
  for (int i = 0; i < 8; ++i) {
    const double xi = x(i, 0);
    const auto p = gp.predict(&xi);
    CHECK(p.mean == Approx(y[i]).margin(1e-4));
    CHECK(p.sd < 1e-3);
    CHECK(gp.predict_mean(&xi) == Approx(p.mean).margin(1e-12));
  }
  // Between the points it is less sure, and still close to the smooth function.
  const double mid = 0.5 / 7.0;
  const auto p = gp.predict(&mid);
  CHECK(p.sd > 1e-3);
  CHECK(p.mean == Approx(std::sin(6 * mid)).margin(0.05));
}

TEST_CASE("the marginal likelihood's gradient agrees with finite differences", "[emulator]") {
  const auto gp = noisy_2d(25, 0.05, 0.02, 7);
  const std::vector<double> theta = {std::log(0.8), std::log(0.4), std::log(1.3), std::log(0.01)};
  std::vector<double> gradient(4);
  gp.log_marginal_likelihood(theta, &gradient);
  for (std::size_t k = 0; k < 4; ++k) {
    auto plus = theta, minus = theta;
    plus[k] += 1e-5;
    minus[k] -= 1e-5;
    const double fd = (gp.log_marginal_likelihood(plus, nullptr) - gp.log_marginal_likelihood(minus, nullptr)) / 2e-5;
    CHECK(gradient[k] == Approx(fd).epsilon(1e-4).margin(1e-6));
  }
}

TEST_CASE("the closed-form leave-one-out equals conditioning without the point", "[emulator]") {
  auto gp = noisy_2d(20, 0.05, 0.03, 11);
  gp.fit();
  const std::size_t left = 5;
  const auto n = static_cast<Eigen::Index>(gp.size());
  Eigen::MatrixXd x(n - 1, 2);
  Eigen::VectorXd y(n - 1), var(n - 1);
  for (Eigen::Index i = 0, r = 0; i < n; ++i) {
    if (i == static_cast<Eigen::Index>(left)) continue;
    x.row(r) = gp.x().row(i);
    y[r] = gp.y()[i];
    var[r] = gp.point_variance()[i];
    ++r;
  }
  // The same standardisation as the full process (its offset and scale), the same hyperparameters.
  GaussianProcess rest(x, y, var);
  auto h = gp.hyperparameters();
  const double ratio = gp.y_scale() / rest.y_scale();
  h.signal_variance *= ratio * ratio;
  h.nugget *= ratio * ratio;
  rest.set_hyperparameters(h);
  const double xl[2] = {gp.x()(static_cast<Eigen::Index>(left), 0), gp.x()(static_cast<Eigen::Index>(left), 1)};
  const auto loo = gp.leave_one_out(left);
  const auto p = rest.predict(xl);
  // The refit's mean differs by the offsets' difference times the weight of a constant; with
  // offsets equal to within the data's spread it is small: compare the LOO residual variance instead.
  const double own = gp.point_variance()[static_cast<Eigen::Index>(left)] + gp.nugget_sd() * gp.nugget_sd();
  CHECK(loo.sd * loo.sd == Approx(p.sd * p.sd + own).epsilon(0.02));
  CHECK(loo.mean == Approx(p.mean).margin(0.02));
}

TEST_CASE("the nugget is the scatter the point variances do not explain", "[emulator]") {
  // Scatter of SD 0.1, of which the points declare 0.05: the nugget must find the other √(0.1²-0.05²).
  auto gp = noisy_2d(120, 0.1, 0.05, 3);
  gp.fit();
  CHECK(gp.nugget_sd() == Approx(std::sqrt(0.01 - 0.0025)).epsilon(0.35));
}

TEST_CASE("the 95 % bands cover about 95 % of held-out points of a smooth function", "[emulator]") {
  const double noise = 0.05;
  auto gp = noisy_2d(80, noise, noise, 21);
  gp.fit();
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  int inside = 0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    const double x[2] = {u(rng), u(rng)};
    const double observed = smooth(x[0], x[1]) + noise * g(rng);
    const auto p = gp.predict(x);
    const double sd = std::sqrt(p.sd * p.sd + noise * noise + gp.nugget_sd() * gp.nugget_sd());
    if (std::abs(observed - p.mean) <= 1.96 * sd) ++inside;
  }
  const double coverage = static_cast<double>(inside) / trials;
  CHECK(coverage > 0.90);
  CHECK(coverage < 0.99);
}
