#include "emulator/gaussian_process.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <random>
#include <stdexcept>

namespace rheo::emulator {
namespace {

constexpr double sqrt5 = 2.23606797749979;

// Matérn 5/2 correlation at scaled distance r (Rasmussen & Williams Eq. 4.17).
inline double matern52(double r) { return (1 + sqrt5 * r + 5.0 / 3.0 * r * r) * std::exp(-sqrt5 * r); }

}  // namespace

GaussianProcess::GaussianProcess(Eigen::MatrixXd x, Eigen::VectorXd y, Eigen::VectorXd point_variance)
    : x_(std::move(x)), y_(std::move(y)), point_variance_(std::move(point_variance)) {
  if (x_.rows() != y_.size() || y_.size() != point_variance_.size())
    throw std::invalid_argument("GaussianProcess: inputs, outputs and point variances differ in length");
  if (x_.rows() < 2) throw std::invalid_argument("GaussianProcess: needs at least two training points");
  y_offset_ = y_.mean();
  const double var = (y_.array() - y_offset_).square().sum() / static_cast<double>(y_.size() - 1);
  y_scale_ = var > 0 ? std::sqrt(var) : 1.0;
  z_ = (y_.array() - y_offset_) / y_scale_;
  zvar_ = point_variance_ / (y_scale_ * y_scale_);
  hyper_.length_scales.assign(static_cast<std::size_t>(x_.cols()), 0.5);
}

double GaussianProcess::kernel(const double* a, const double* b) const {
  double r2 = 0;
  for (std::size_t k = 0; k < inverse_length_.size(); ++k) {
    const double d = (a[k] - b[k]) * inverse_length_[k];
    r2 += d * d;
  }
  return hyper_.signal_variance * matern52(std::sqrt(r2));
}

double GaussianProcess::log_marginal_likelihood(const std::vector<double>& theta, std::vector<double>* gradient) const {
  const auto n = x_.rows();
  const auto d = x_.cols();
  const double s2 = std::exp(theta[0]);
  std::vector<double> inv_l(static_cast<std::size_t>(d));
  for (Eigen::Index k = 0; k < d; ++k)
    inv_l[static_cast<std::size_t>(k)] = std::exp(-theta[static_cast<std::size_t>(1 + k)]);
  const double nugget = std::exp(theta[static_cast<std::size_t>(1 + d)]);
  Eigen::MatrixXd corr(n, n), decay(n, n);  // Matérn correlation, and (5/3)(1+√5 r)e^{-√5 r} for the gradient
  for (Eigen::Index i = 0; i < n; ++i) {
    corr(i, i) = 1;
    decay(i, i) = 5.0 / 3.0;
    for (Eigen::Index j = 0; j < i; ++j) {
      double r2 = 0;
      for (Eigen::Index k = 0; k < d; ++k) {
        const double t = (x_(i, k) - x_(j, k)) * inv_l[static_cast<std::size_t>(k)];
        r2 += t * t;
      }
      const double r = std::sqrt(r2);
      const double e = std::exp(-sqrt5 * r);
      corr(i, j) = corr(j, i) = (1 + sqrt5 * r + 5.0 / 3.0 * r2) * e;
      decay(i, j) = decay(j, i) = 5.0 / 3.0 * (1 + sqrt5 * r) * e;
    }
  }
  Eigen::MatrixXd kmat = s2 * corr;
  kmat.diagonal().array() += zvar_.array() + nugget;
  Eigen::LLT<Eigen::MatrixXd> llt(kmat);
  if (llt.info() != Eigen::Success) {
    if (gradient) std::fill(gradient->begin(), gradient->end(), 0.0);
    return -1e30;
  }
  const Eigen::VectorXd alpha = llt.solve(z_);
  const Eigen::MatrixXd& lower = llt.matrixLLT();
  const double log_det = 2 * lower.diagonal().array().log().sum();
  // log p(z) = -½ zᵀK⁻¹z - ½ log|K| - n/2 log 2π (Rasmussen & Williams Eq. 2.30).
  const double value = -0.5 * z_.dot(alpha) - 0.5 * log_det - 0.5 * static_cast<double>(n) * std::log(2 * M_PI);
  if (gradient) {
    // ∂/∂θ = ½ tr((ααᵀ - K⁻¹) ∂K/∂θ) (Rasmussen & Williams Eq. 5.9).
    Eigen::MatrixXd w = llt.solve(Eigen::MatrixXd::Identity(n, n));
    w = alpha * alpha.transpose() - w;
    (*gradient)[0] = 0.5 * (w.array() * (s2 * corr).array()).sum();
    for (Eigen::Index k = 0; k < d; ++k) {
      // ∂k/∂log l_k = s² (5/3)(1+√5 r) e^{-√5 r} (Δx_k / l_k)².
      double g = 0;
      const double il = inv_l[static_cast<std::size_t>(k)];
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < i; ++j) {
          const double t = (x_(i, k) - x_(j, k)) * il;
          g += 2 * w(i, j) * decay(i, j) * t * t;
        }
      (*gradient)[static_cast<std::size_t>(1 + k)] = 0.5 * s2 * g;
    }
    (*gradient)[static_cast<std::size_t>(1 + d)] = 0.5 * nugget * w.trace();
  }
  return value;
}

double GaussianProcess::fit(const FitOptions& options) {
  const auto d = static_cast<std::size_t>(x_.cols());
  const std::size_t dim = d + 2;
  std::vector<double> lower(dim), upper(dim);
  lower[0] = std::log(0.05);
  upper[0] = std::log(20.0);
  for (std::size_t k = 0; k < d; ++k) {
    lower[1 + k] = std::log(options.min_length);
    upper[1 + k] = std::log(options.max_length);
  }
  lower[1 + d] = std::log(options.fit_nugget ? options.min_nugget : options.fixed_nugget);
  upper[1 + d] = options.fit_nugget ? std::log(options.max_nugget) : lower[1 + d];

  struct Objective {
    const GaussianProcess* gp;
    bool fixed_nugget;
    double nugget_log;
    std::size_t evaluations = 0;
  } objective{this, !options.fit_nugget, lower[1 + d]};
  auto function = [](const std::vector<double>& theta, std::vector<double>& grad, void* data) -> double {
    auto* o = static_cast<Objective*>(data);
    ++o->evaluations;
    std::vector<double> t = theta;
    if (o->fixed_nugget) t.back() = o->nugget_log;
    const double v = o->gp->log_marginal_likelihood(t, grad.empty() ? nullptr : &grad);
    if (!grad.empty() && o->fixed_nugget) grad.back() = 0;
    return v;
  };
  if (!options.fit_nugget) upper[1 + d] = lower[1 + d];

  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<double> best;
  double best_value = -std::numeric_limits<double>::infinity();
  for (int start = 0; start < std::max(1, options.starts); ++start) {
    std::vector<double> theta(dim);
    if (start == 0) {
      theta[0] = 0;
      for (std::size_t k = 0; k < d; ++k) theta[1 + k] = std::log(0.5);
      theta[1 + d] = options.fit_nugget ? std::log(1e-2) : lower[1 + d];
    } else {
      for (std::size_t k = 0; k < dim; ++k) theta[k] = lower[k] + unit(rng) * (upper[k] - lower[k]);
      theta[0] = std::log(0.3) + unit(rng) * std::log(10.0);
      // Length scales drawn between 0.1 and 3 (the useful range on [0, 1] inputs).
      for (std::size_t k = 0; k < d; ++k) theta[1 + k] = std::log(0.1) + unit(rng) * std::log(30.0);
    }
    for (std::size_t k = 0; k < dim; ++k) theta[k] = std::clamp(theta[k], lower[k], upper[k]);
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(dim));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_max_objective(function, &objective);
    opt.set_ftol_rel(1e-9);
    opt.set_xtol_rel(1e-6);
    opt.set_maxeval(300);
    double value = -std::numeric_limits<double>::infinity();
    try {
      opt.optimize(theta, value);
    } catch (const nlopt::roundoff_limited&) {
      value = log_marginal_likelihood(theta, nullptr);
    } catch (const std::runtime_error&) {
      value = log_marginal_likelihood(theta, nullptr);
    }
    if (value > best_value) {
      best_value = value;
      best = theta;
    }
  }
  if (best.empty()) throw std::runtime_error("GaussianProcess: the marginal likelihood could not be maximised");
  Hyperparameters h;
  h.signal_variance = std::exp(best[0]);
  h.length_scales.resize(d);
  for (std::size_t k = 0; k < d; ++k) h.length_scales[k] = std::exp(best[1 + k]);
  h.nugget = std::exp(options.fit_nugget ? best[1 + d] : lower[1 + d]);
  set_hyperparameters(h);
  return best_value;
}

void GaussianProcess::set_hyperparameters(const Hyperparameters& h) {
  if (h.length_scales.size() != static_cast<std::size_t>(x_.cols()))
    throw std::invalid_argument("GaussianProcess: one length scale per input expected");
  hyper_ = h;
  condition();
}

void GaussianProcess::condition() {
  inverse_length_.resize(hyper_.length_scales.size());
  for (std::size_t k = 0; k < inverse_length_.size(); ++k) inverse_length_[k] = 1 / hyper_.length_scales[k];
  const auto n = x_.rows();
  // Row-major copy of the inputs for the prediction loops.
  xrow_.resize(static_cast<std::size_t>(n * x_.cols()));
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index k = 0; k < x_.cols(); ++k)
      xrow_[static_cast<std::size_t>(i * x_.cols() + k)] = x_(i, k) * inverse_length_[static_cast<std::size_t>(k)];
  Eigen::MatrixXd kmat(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j <= i; ++j) {
      double r2 = 0;
      for (Eigen::Index k = 0; k < x_.cols(); ++k) {
        const double t =
            xrow_[static_cast<std::size_t>(i * x_.cols() + k)] - xrow_[static_cast<std::size_t>(j * x_.cols() + k)];
        r2 += t * t;
      }
      kmat(i, j) = kmat(j, i) = hyper_.signal_variance * matern52(std::sqrt(r2));
    }
  kmat.diagonal().array() += zvar_.array() + hyper_.nugget;
  cholesky_.compute(kmat);
  if (cholesky_.info() != Eigen::Success)
    throw std::runtime_error("GaussianProcess: the covariance matrix is not positive definite");
  alpha_ = cholesky_.solve(z_);
  k_inverse_.resize(0, 0);
}

double GaussianProcess::predict_mean(const double* x) const {
  const auto d = static_cast<std::size_t>(x_.cols());
  double scaled[16];
  if (d > 16) throw std::invalid_argument("GaussianProcess: at most 16 inputs");
  for (std::size_t k = 0; k < d; ++k) scaled[k] = x[k] * inverse_length_[k];
  double sum = 0;
  const double* row = xrow_.data();
  for (Eigen::Index i = 0; i < x_.rows(); ++i, row += d) {
    double r2 = 0;
    for (std::size_t k = 0; k < d; ++k) {
      const double t = row[k] - scaled[k];
      r2 += t * t;
    }
    sum += alpha_[i] * matern52(std::sqrt(r2));
  }
  return y_offset_ + y_scale_ * hyper_.signal_variance * sum;
}

Prediction GaussianProcess::predict(const double* x) const {
  const auto d = static_cast<std::size_t>(x_.cols());
  double scaled[16];
  if (d > 16) throw std::invalid_argument("GaussianProcess: at most 16 inputs");
  for (std::size_t k = 0; k < d; ++k) scaled[k] = x[k] * inverse_length_[k];
  Eigen::VectorXd kstar(x_.rows());
  const double* row = xrow_.data();
  for (Eigen::Index i = 0; i < x_.rows(); ++i, row += d) {
    double r2 = 0;
    for (std::size_t k = 0; k < d; ++k) {
      const double t = row[k] - scaled[k];
      r2 += t * t;
    }
    kstar[i] = hyper_.signal_variance * matern52(std::sqrt(r2));
  }
  // mean = k*ᵀα, var = k(x,x) - vᵀv with v = L⁻¹k* (Rasmussen & Williams Algorithm 2.1).
  const double mean = kstar.dot(alpha_);
  cholesky_.matrixL().solveInPlace(kstar);
  const double var = std::max(0.0, hyper_.signal_variance - kstar.squaredNorm());
  return {y_offset_ + y_scale_ * mean, y_scale_ * std::sqrt(var)};
}

Prediction GaussianProcess::leave_one_out(std::size_t i) const {
  if (k_inverse_.size() == 0) k_inverse_ = cholesky_.solve(Eigen::MatrixXd::Identity(x_.rows(), x_.rows()));
  const auto ii = static_cast<Eigen::Index>(i);
  const double kii = k_inverse_(ii, ii);
  // μ_-i = z_i - [K⁻¹z]_i / [K⁻¹]_ii, σ²_-i = 1 / [K⁻¹]_ii (Rasmussen & Williams Eqs. 5.10-5.12).
  return {y_offset_ + y_scale_ * (z_[ii] - alpha_[ii] / kii), y_scale_ * std::sqrt(1 / kii)};
}

}  // namespace rheo::emulator
