#include "diagnose/fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <random>

namespace rheo::diagnose {
namespace {

constexpr double log_noise_low = -11.5, log_noise_high = -0.7;  // 1e-5 .. 0.5 in τ/σ
// A visit's τ/σ does not repeat better than this between visits of one fill, whatever its window
// SE says (the bed's state, the tare's own error): without a floor a few visits let σ_r collapse
// and any wiggle looks significant.
constexpr double log_visit_scatter_floor = -7.6;  // 5e-4 in τ/σ

double to_physical(const ParameterSpec& s, double z) {
  return s.log_scale ? std::exp(std::log(s.low) + z * (std::log(s.high) - std::log(s.low)))
                     : s.low + z * (s.high - s.low);
}
double to_unit(const ParameterSpec& s, double x) {
  const double z = s.log_scale ? (std::log(x) - std::log(s.low)) / (std::log(s.high) - std::log(s.low))
                               : (x - s.low) / (s.high - s.low);
  return std::clamp(z, 0.0, 1.0);
}

struct Objective {
  const Model& model;
  const std::vector<Term>& terms;
  const std::vector<ParameterSpec>& specs;
  const std::vector<char>& use;
  Prediction p;
  std::vector<double> theta;
  int evaluations = 0;

  double operator()(const std::vector<double>& x) {
    ++evaluations;
    const std::size_t k = specs.size();
    theta.resize(k);
    for (std::size_t j = 0; j < k; ++j) theta[j] = to_physical(specs[j], x[j]);
    predict(model, terms, theta, p);
    const Noise noise{std::exp(x[k]), std::exp(x[k + 1])};
    const double ll = model.fit(p, noise, use).loglik;
    return std::isfinite(ll) ? -ll : 1e300;
  }
};

double nlopt_trampoline(const std::vector<double>& x, std::vector<double>&, void* data) {
  return (*static_cast<Objective*>(data))(x);
}

std::vector<ParameterSpec> specs_of(const Model& model, const std::vector<Term>& terms) {
  std::vector<ParameterSpec> specs;
  for (const auto& t : terms) {
    const auto variants = t.candidate->variants(model.visits());
    for (const auto& s : variants.at(t.variant).parameters) specs.push_back(s);
  }
  return specs;
}

std::size_t count_used(const std::vector<char>& use) {
  return static_cast<std::size_t>(std::count(use.begin(), use.end(), 1));
}

}  // namespace

void predict(const Model& model, const std::vector<Term>& terms, const std::vector<double>& theta, Prediction& p) {
  const auto& v = model.visits();
  p.reset(v.size());
  std::size_t offset = 0;
  for (const auto& t : terms) {
    const std::size_t k = t.candidate->variants(v).at(t.variant).parameters.size();
    t.candidate->apply(v, model.baseline(), t.variant, std::span<const double>(theta).subspan(offset, k), p);
    offset += k;
  }
}

ModelFit fit_model(const Model& model, const std::vector<Term>& terms, const std::vector<char>& use,
                   const FitOptions& options, const ModelFit* start) {
  ModelFit best;
  best.terms = terms;
  best.specs = specs_of(model, terms);
  const std::size_t k = best.specs.size();
  const std::size_t dim = k + 2;
  Objective objective{model, terms, best.specs, use, {}, {}, 0};

  std::vector<std::vector<double>> starts;
  if (start && start->theta.size() == k) {
    std::vector<double> x(dim);
    for (std::size_t j = 0; j < k; ++j) x[j] = to_unit(best.specs[j], start->theta[j]);
    x[k] = std::clamp(std::log(start->noise.sigma_r), log_visit_scatter_floor, log_noise_high);
    x[k + 1] = std::clamp(std::log(start->noise.tau_fill), log_noise_low, log_noise_high);
    starts.push_back(x);
  }
  const int extra = options.extra_starts >= 0 ? options.extra_starts : static_cast<int>(2 + 4 * k);
  std::mt19937_64 rng(options.seed * 7919 + k);
  std::uniform_real_distribution<double> unit(0.02, 0.98);
  for (int s = 0; s < extra; ++s) {
    std::vector<double> x(dim);
    for (std::size_t j = 0; j < k; ++j) x[j] = s == 0 ? 0.5 : unit(rng);
    x[k] = std::log(s % 2 == 0 ? 0.01 : 0.003);
    x[k + 1] = std::log(s % 2 == 0 ? 0.01 : 0.002);
    starts.push_back(x);
  }

  std::vector<double> lower(dim, 0.0), upper(dim, 1.0);
  lower[k] = log_visit_scatter_floor;
  lower[k + 1] = log_noise_low;
  upper[k] = upper[k + 1] = log_noise_high;
  double best_value = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  for (auto x : starts) {
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(dim));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(nlopt_trampoline, &objective);
    opt.set_xtol_rel(1e-7);
    opt.set_ftol_abs(1e-9);
    opt.set_maxeval(options.max_evaluations);
    double value = objective(x);
    try {
      opt.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {
    } catch (const std::runtime_error&) {
    }
    value = objective(x);
    if (value < best_value) {
      best_value = value;
      best_x = x;
    }
  }

  best.theta.resize(k);
  for (std::size_t j = 0; j < k; ++j) best.theta[j] = to_physical(best.specs[j], best_x[j]);
  best.noise = {std::exp(best_x[k]), std::exp(best_x[k + 1])};
  Prediction p;
  predict(model, terms, best.theta, p);
  best.gls = model.fit(p, best.noise, use);
  best.loglik = best.gls.loglik;
  best.parameters = static_cast<int>(model.baseline().curves() + 1 + 2 + k);
  best.bic = -2 * best.loglik + best.parameters * std::log(static_cast<double>(count_used(use)));
  best.ci_low = best.ci_high = best.theta;
  return best;
}

void laplace_intervals(const Model& model, ModelFit& fit, const std::vector<char>& use) {
  const std::size_t k = fit.specs.size();
  if (k == 0) return;
  // Work coordinates: log of log-scale parameters and of the noise, the parameter itself otherwise.
  const std::size_t dim = k + 2;
  std::vector<double> w(dim), step(dim);
  for (std::size_t j = 0; j < k; ++j) {
    const auto& s = fit.specs[j];
    w[j] = s.log_scale ? std::log(fit.theta[j]) : fit.theta[j];
    step[j] = 1e-3 * (s.log_scale ? std::log(s.high / s.low) : s.high - s.low);
  }
  w[k] = std::log(fit.noise.sigma_r);
  w[k + 1] = std::log(fit.noise.tau_fill);
  step[k] = step[k + 1] = 1e-2;
  Prediction p;
  auto nll = [&](const std::vector<double>& x) {
    std::vector<double> theta(k);
    for (std::size_t j = 0; j < k; ++j) theta[j] = fit.specs[j].log_scale ? std::exp(x[j]) : x[j];
    predict(model, fit.terms, theta, p);
    return -model.fit(p, {std::exp(x[k]), std::exp(x[k + 1])}, use).loglik;
  };
  const double f0 = nll(w);
  Eigen::MatrixXd H(static_cast<Eigen::Index>(dim), static_cast<Eigen::Index>(dim));
  for (std::size_t a = 0; a < dim; ++a) {
    for (std::size_t b = a; b < dim; ++b) {
      auto x = w;
      double h;
      if (a == b) {
        x[a] = w[a] + step[a];
        const double fp = nll(x);
        x[a] = w[a] - step[a];
        const double fm = nll(x);
        h = (fp - 2 * f0 + fm) / (step[a] * step[a]);
      } else {
        auto at = [&](double sa, double sb) {
          auto y = w;
          y[a] += sa * step[a];
          y[b] += sb * step[b];
          return nll(y);
        };
        h = (at(1, 1) - at(1, -1) - at(-1, 1) + at(-1, -1)) / (4 * step[a] * step[b]);
      }
      H(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = h;
      H(static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(a)) = h;
    }
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
  const bool ok = ldlt.info() == Eigen::Success && ldlt.isPositive();
  const Eigen::MatrixXd cov =
      ok ? Eigen::MatrixXd(ldlt.solve(Eigen::MatrixXd::Identity(H.rows(), H.cols())))
         : Eigen::MatrixXd::Constant(H.rows(), H.cols(), std::numeric_limits<double>::infinity());
  for (std::size_t j = 0; j < k; ++j) {
    const double var = cov(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j));
    const double half = (ok && var > 0) ? 1.959964 * std::sqrt(var) : std::numeric_limits<double>::infinity();
    const auto& s = fit.specs[j];
    if (s.log_scale) {
      fit.ci_low[j] = std::exp(w[j] - half);
      fit.ci_high[j] = std::exp(w[j] + half);
    } else {
      fit.ci_low[j] = w[j] - half;
      fit.ci_high[j] = w[j] + half;
    }
  }
}

std::vector<std::vector<std::size_t>> interleaved_folds(const VisitColumns& v, const std::vector<char>& use) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (use[i]) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return v.log[a] != v.log[b] ? v.log[a] < v.log[b] : v.gamma_dot_per_s[a] < v.gamma_dot_per_s[b];
  });
  std::vector<std::vector<std::size_t>> folds(5);
  for (std::size_t r = 0; r < order.size(); ++r) folds[r % 5].push_back(order[r]);
  std::erase_if(folds, [](const auto& f) { return f.empty(); });
  return folds;
}

std::vector<std::vector<std::size_t>> heldout_folds(const VisitColumns& v, const std::vector<char>& use) {
  if (v.fills < 3) return interleaved_folds(v, use);
  std::vector<std::vector<std::size_t>> folds(v.fills);
  for (std::size_t i = 0; i < v.size(); ++i)
    if (use[i]) folds[static_cast<std::size_t>(v.fill[i])].push_back(i);
  std::erase_if(folds, [](const auto& f) { return f.empty(); });
  return folds;
}

namespace {

// Root-mean-square of `residual(f, i)` over the held-out visits, each fold refitted from `full`
// (a residual of NaN is a visit that cannot be predicted). Held-out error that could not be
// measured on at least half the visits is no evidence: infinity.
template <class Residual>
double heldout_error(const Model& model, const ModelFit& full, const std::vector<std::vector<std::size_t>>& folds,
                     const std::vector<char>& use, const FitOptions& options, Residual residual) {
  double sum = 0;
  std::size_t count = 0;
  FitOptions local = options;
  local.extra_starts = 0;
  local.max_evaluations = std::min(options.max_evaluations, 300);
  for (const auto& fold : folds) {
    std::vector<char> train = use;
    for (std::size_t i : fold) train[i] = 0;
    if (count_used(train) < static_cast<std::size_t>(full.parameters) + 2) continue;
    const ModelFit f = fit_model(model, full.terms, train, local, &full);
    for (std::size_t i : fold) {
      const double r = residual(f, i);
      if (std::isnan(r)) continue;
      sum += r * r;
      ++count;
    }
  }
  if (2 * count < count_used(use)) return std::numeric_limits<double>::infinity();
  return std::sqrt(sum / static_cast<double>(count));
}

}  // namespace

double heldout_rmse(const Model& model, const ModelFit& full, const std::vector<std::vector<std::size_t>>& folds,
                    const std::vector<char>& use, const FitOptions& options) {
  const auto& v = model.visits();
  return heldout_error(model, full, folds, use, options, [&](const ModelFit& f, std::size_t i) {
    return v.ratio[i] - (f.gls.fitted[i] + f.gls.fill_offset[static_cast<std::size_t>(v.fill[i])]);
  });
}

double height_heldout_rmse(const Model& model, const ModelFit& full, const std::vector<std::vector<std::size_t>>& folds,
                           const std::vector<char>& use, const FitOptions& options) {
  if (!model.fits_heights()) return std::numeric_limits<double>::infinity();
  const auto& v = model.visits();
  return heldout_error(model, full, folds, use, options, [&](const ModelFit& f, std::size_t i) {
    const double pred = f.gls.height_fitted[i];
    // A fill with no visit left to set its level cannot be predicted.
    return pred > 0 ? v.delta_mm[i] - pred : std::numeric_limits<double>::quiet_NaN();
  });
}

}  // namespace rheo::diagnose
