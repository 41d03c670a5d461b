#include "emulator/calibrate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <nlopt.hpp>
#include <random>
#include <stdexcept>

namespace rheo::emulator {
namespace {

// The negative log likelihood of the measured points as a function of the fitted parameters.
class Likelihood {
 public:
  Likelihood(const Emulator& e, const std::vector<CalibratedPoint>& points, const std::vector<std::size_t>& fitted,
             std::vector<double> base)
      : e_(e), points_(points), fitted_(fitted), base_(std::move(base)) {
    log_i_ = *e.input_index(log_inertial_number);
    sigma_ = e.input_index("normal-stress-Pa");
  }

  // NLL = Σ ½ (y - m)²/v, v = SE² + SD_emulator² held fixed (Gaussian likelihood; constants dropped).
  double operator()(const std::vector<double>& raw) const {
    ++evaluations;
    std::vector<double> x = base_;
    for (std::size_t k = 0; k < fitted_.size(); ++k) x[fitted_[k]] = raw[k];
    double nll = 0;
    for (const auto& p : points_) nll += point_nll(x, p);
    return nll;
  }

  double point_nll(std::vector<double>& x, const CalibratedPoint& p) const {
    x[log_i_] = p.log10_I;
    if (sigma_) x[*sigma_] = p.measured.sigma_Pa;
    const double r = p.measured.ratio - e_.predict_ratio_mean(x.data());
    const double v = variance_[static_cast<std::size_t>(&p - points_.data())];
    return 0.5 * r * r / v;
  }

  // Each point's variance, SE² + the emulator's SD² at `raw`: held fixed while the parameters
  // move (plug-in weights, renewed between rounds), so that the fit is not drawn to where the
  // emulator is least sure, which a likelihood with θ-dependent variances prefers when the
  // measurement lies far from every emulated curve.
  void set_variances(const std::vector<double>& raw) {
    std::vector<double> x = full(raw);
    variance_.clear();
    for (const auto& p : points_) {
      x[log_i_] = p.log10_I;
      if (sigma_) x[*sigma_] = p.measured.sigma_Pa;
      const double sd = e_.predict_ratio(x.data()).sd;
      variance_.push_back(std::max(p.measured.ratio_se * p.measured.ratio_se + sd * sd, 1e-12));
    }
  }

  std::vector<double> full(const std::vector<double>& raw) const {
    std::vector<double> x = base_;
    for (std::size_t k = 0; k < fitted_.size(); ++k) x[fitted_[k]] = raw[k];
    return x;
  }

  mutable std::size_t evaluations = 0;

 private:
  const Emulator& e_;
  const std::vector<CalibratedPoint>& points_;
  const std::vector<std::size_t>& fitted_;
  std::vector<double> base_;
  std::size_t log_i_;
  std::optional<std::size_t> sigma_;
  std::vector<double> variance_;
};

double nlopt_function(const std::vector<double>& u, std::vector<double>&, void* data) {
  auto* f = static_cast<std::function<double(const std::vector<double>&)>*>(data);
  return (*f)(u);
}

Eigen::MatrixXd correlation_of(const Eigen::MatrixXd& cov) {
  Eigen::MatrixXd c = cov;
  for (Eigen::Index i = 0; i < cov.rows(); ++i)
    for (Eigen::Index j = 0; j < cov.cols(); ++j) c(i, j) = cov(i, j) / std::sqrt(cov(i, i) * cov(j, j));
  return c;
}

}  // namespace

FitQuality fit_quality(const std::vector<double>& measured, const std::vector<double>& predicted) {
  FitQuality q;
  if (measured.empty()) return q;
  double mean = 0;
  for (const double m : measured) mean += m;
  mean /= static_cast<double>(measured.size());
  double ss_res = 0, ss_tot = 0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    ss_res += (measured[i] - predicted[i]) * (measured[i] - predicted[i]);
    ss_tot += (measured[i] - mean) * (measured[i] - mean);
  }
  q.rmse = std::sqrt(ss_res / static_cast<double>(measured.size()));
  q.r_squared = ss_tot > 0 ? 1 - ss_res / ss_tot : (ss_res == 0 ? 1.0 : 0.0);
  return q;
}

Calibration calibrate(const Emulator& e, const std::vector<MeasuredPoint>& measured,
                      const CalibrationOptions& options) {
  Calibration c;
  std::vector<std::string> names = options.free.empty() ? e.free_parameters() : options.free;
  for (const auto& n : names)
    if (std::find(e.free_parameters().begin(), e.free_parameters().end(), n) == e.free_parameters().end() ||
        n == "normal-stress-Pa")
      throw std::runtime_error(fmt::format("calibrate: '{}' is not a free parameter of the emulator (it has: {})", n,
                                           fmt::join(e.free_parameters(), ", ")));
  if (names.empty()) throw std::runtime_error("calibrate: no parameter to fit");
  c.names = names;
  // The base input vector: mid-range for what is neither fitted nor given.
  std::vector<double> base(e.inputs().size());
  std::vector<std::size_t> fitted;
  for (std::size_t k = 0; k < e.inputs().size(); ++k) {
    const auto& in = e.inputs()[k];
    base[k] = 0.5 * (in.low + in.high);
    if (in.name == log_inertial_number || in.name == "normal-stress-Pa") continue;
    if (std::find(names.begin(), names.end(), in.name) != names.end()) continue;
    const auto it = options.fixed.find(in.name);
    if (it != options.fixed.end()) base[k] = it->second;
    c.held[in.name] = base[k];
  }
  for (const auto& n : names) fitted.push_back(*e.input_index(n));

  // Measured points on the emulator's I axis; outside it they are left out (never extrapolated).
  const auto& range_i = e.inputs()[*e.input_index(log_inertial_number)];
  const auto sigma_index = e.input_index("normal-stress-Pa");
  for (const auto& m : measured) {
    if (!(m.gamma_dot_per_s > 0) || !(m.sigma_Pa > 0))
      throw std::runtime_error("calibrate: a measured point without a positive rate or normal stress");
    // I = γ̇ d √(ρ_p/σ_n) (GDR MiDi 2004).
    const double I = m.gamma_dot_per_s * e.particle_d_mm * 1e-3 * std::sqrt(e.particle_density_kg_m3 / m.sigma_Pa);
    CalibratedPoint p{m, std::log10(I), 0, 0};
    const double tol = 0.02 * (range_i.high - range_i.low);
    bool inside = p.log10_I >= range_i.low - tol && p.log10_I <= range_i.high + tol;
    if (sigma_index) {
      const auto& rs = e.inputs()[*sigma_index];
      inside = inside && m.sigma_Pa >= rs.low * 0.98 && m.sigma_Pa <= rs.high * 1.02;
    }
    if (inside)
      c.points.push_back(p);
    else
      ++c.outside_range;
  }
  if (c.outside_range > 0)
    c.warnings.push_back(
        fmt::format("{} measured point(s) lie outside the emulator's range of I ({:.2e} to {:.2e}) "
                    "and were left out",
                    c.outside_range, std::pow(10, range_i.low), std::pow(10, range_i.high)));
  if (c.points.size() < names.size())
    throw std::runtime_error(
        fmt::format("calibrate: {} measured point(s) inside the emulator's range, fewer than the "
                    "{} parameters to fit",
                    c.points.size(), names.size()));

  Likelihood nll(e, c.points, fitted, base);
  const std::size_t p = names.size();
  std::vector<double> low(p), high(p);
  for (std::size_t k = 0; k < p; ++k) {
    low[k] = e.inputs()[fitted[k]].low;
    high[k] = e.inputs()[fitted[k]].high;
  }
  auto raw_of = [&](const std::vector<double>& u) {
    std::vector<double> raw(p);
    for (std::size_t k = 0; k < p; ++k) raw[k] = low[k] + u[k] * (high[k] - low[k]);
    return raw;
  };
  std::function<double(const std::vector<double>&)> objective = [&](const std::vector<double>& u) {
    return nll(raw_of(u));
  };
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<double> best_u(p, 0.5);
  double best = std::numeric_limits<double>::infinity();
  // Three rounds: weights from the previous optimum (the first from the middle of the range).
  for (int round = 0; round < 3; ++round) {
    nll.set_variances(raw_of(best_u));
    best = std::numeric_limits<double>::infinity();
    const std::vector<double> previous = best_u;
    for (int start = 0; start < std::max(1, options.starts); ++start) {
      std::vector<double> u = previous;
      if (start > 0)
        for (auto& v : u) v = unit(rng);
      nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(p));
      opt.set_lower_bounds(std::vector<double>(p, 0.0));
      opt.set_upper_bounds(std::vector<double>(p, 1.0));
      opt.set_min_objective(nlopt_function, &objective);
      opt.set_xtol_abs(1e-6);
      opt.set_maxeval(600);
      double value = 0;
      try {
        opt.optimize(u, value);
      } catch (const std::exception&) {
        value = objective(u);
      }
      if (value < best) {
        best = value;
        best_u = u;
      }
    }
  }
  nll.set_variances(raw_of(best_u));
  best = objective(best_u);
  const std::vector<double> optimum = raw_of(best_u);
  c.negative_log_likelihood = best;

  // Laplace: the covariance is the inverse Hessian of the NLL at the optimum (central differences).
  Eigen::MatrixXd hessian(p, p);
  std::vector<double> h(p);
  for (std::size_t k = 0; k < p; ++k) h[k] = 2e-3 * (high[k] - low[k]);
  auto at = [&](std::size_t i, double di, std::size_t j, double dj) {
    std::vector<double> x = optimum;
    x[i] += di;
    x[j] += dj;
    return nll(x);
  };
  for (std::size_t i = 0; i < p; ++i) {
    hessian(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) =
        (at(i, h[i], i, 0) - 2 * best + at(i, -h[i], i, 0)) / (h[i] * h[i]);
    for (std::size_t j = 0; j < i; ++j) {
      const double v = (at(i, h[i], j, h[j]) - at(i, h[i], j, -h[j]) - at(i, -h[i], j, h[j]) + at(i, -h[i], j, -h[j])) /
                       (4 * h[i] * h[j]);
      hessian(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v;
      hessian(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = v;
    }
  }
  Eigen::LLT<Eigen::MatrixXd> llt(hessian);
  Eigen::MatrixXd cov;
  bool laplace_ok = llt.info() == Eigen::Success;
  if (!laplace_ok) c.why_mcmc = "the Hessian of the likelihood is not positive definite at the optimum";
  if (laplace_ok) {
    cov = llt.solve(Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p)));
    for (std::size_t k = 0; k < p && laplace_ok; ++k) {
      const double sd = std::sqrt(cov(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)));
      if (optimum[k] - 1.96 * sd < low[k] || optimum[k] + 1.96 * sd > high[k]) {
        laplace_ok = false;
        c.why_mcmc = fmt::format("the Laplace interval of {} reaches beyond the emulator's range [{:g}, {:g}]",
                                 names[k], low[k], high[k]);
      }
    }
  }
  if (laplace_ok) {
    c.interval_method = "laplace";
    for (std::size_t k = 0; k < p; ++k) {
      const double sd = std::sqrt(cov(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)));
      c.parameters[names[k]] = {optimum[k], optimum[k] - 1.96 * sd, optimum[k] + 1.96 * sd, sd};
    }
    c.correlation = correlation_of(cov);
  } else {
    // Random-walk Metropolis in the scaled box, flat prior on the design's range (Gelman et al.,
    // Bayesian Data Analysis, ch. 12: proposal scale 2.38/√p of the posterior SD).
    c.interval_method = "mcmc";
    std::normal_distribution<double> normal(0, 1);
    std::vector<double> u = best_u, step(p, 0.1);
    if (llt.info() == Eigen::Success)
      for (std::size_t k = 0; k < p; ++k)
        step[k] = std::clamp(2.38 / std::sqrt(static_cast<double>(p)) *
                                 std::sqrt(cov(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k))) /
                                 (high[k] - low[k]),
                             1e-4, 0.3);
    double current = best;
    const int steps = std::max(2000, options.mcmc_steps), burn = steps / 10;
    std::vector<std::vector<double>> samples(p);
    int accepted = 0;
    for (int s = 0; s < steps; ++s) {
      std::vector<double> proposal = u;
      bool inside = true;
      for (std::size_t k = 0; k < p; ++k) {
        proposal[k] += step[k] * normal(rng);
        inside = inside && proposal[k] >= 0 && proposal[k] <= 1;
      }
      if (inside) {
        const double v = objective(proposal);
        if (v < current || unit(rng) < std::exp(current - v)) {
          u = proposal;
          current = v;
          ++accepted;
        }
      }
      // Adapt the step during the burn-in towards an acceptance of about a quarter.
      if (s < burn && s % 100 == 99) {
        const double rate = accepted / 100.0;
        for (auto& st : step) st = std::clamp(st * (rate > 0.25 ? 1.3 : 0.75), 1e-4, 0.5);
        accepted = 0;
      }
      if (s >= burn)
        for (std::size_t k = 0; k < p; ++k) samples[k].push_back(low[k] + u[k] * (high[k] - low[k]));
    }
    const auto n = static_cast<Eigen::Index>(samples[0].size());
    Eigen::MatrixXd m(n, static_cast<Eigen::Index>(p));
    for (std::size_t k = 0; k < p; ++k) {
      auto sorted = samples[k];
      std::sort(sorted.begin(), sorted.end());
      const auto q = [&](double f) {
        return sorted[static_cast<std::size_t>(f * static_cast<double>(sorted.size() - 1))];
      };
      for (Eigen::Index i = 0; i < n; ++i) m(i, static_cast<Eigen::Index>(k)) = samples[k][static_cast<std::size_t>(i)];
      double mean = 0;
      for (const double v : samples[k]) mean += v;
      mean /= static_cast<double>(samples[k].size());
      double var = 0;
      for (const double v : samples[k]) var += (v - mean) * (v - mean);
      var /= static_cast<double>(samples[k].size() - 1);
      c.parameters[names[k]] = {optimum[k], std::min(q(0.025), optimum[k]), std::max(q(0.975), optimum[k]),
                                std::sqrt(var)};
    }
    const Eigen::MatrixXd centred = m.rowwise() - m.colwise().mean();
    c.correlation = correlation_of(centred.transpose() * centred / static_cast<double>(n - 1));
  }
  for (std::size_t k = 0; k < p; ++k)
    if (best_u[k] < 0.005 || best_u[k] > 0.995)
      c.warnings.push_back(
          fmt::format("{} = {:.4g} is at the edge of the emulator's range [{:g}, {:g}]: the measurement "
                      "may want a value outside the design",
                      names[k], optimum[k], low[k], high[k]));
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const double r = c.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      if (std::abs(r) > options.trade_off_correlation)
        c.warnings.push_back(
            fmt::format("{} and {} trade off (correlation {:+.2f}): this curve cannot tell them apart; "
                        "fix one (--free) or add a measurement that moves them differently",
                        names[j], names[i], r));
    }

  // The fit at the optimum: emulator mean and SD at each point, R², RMSE, χ².
  std::vector<double> x = nll.full(optimum);
  std::vector<double> ys, ms;
  for (auto& pt : c.points) {
    x[*e.input_index(log_inertial_number)] = pt.log10_I;
    if (sigma_index) x[*sigma_index] = pt.measured.sigma_Pa;
    const auto pred = e.predict_ratio(x.data());
    pt.emulator_mean = pred.mean;
    pt.emulator_sd = pred.sd;
    ys.push_back(pt.measured.ratio);
    ms.push_back(pred.mean);
    const double r = pt.measured.ratio - pred.mean;
    c.chi2 += r * r / (pt.measured.ratio_se * pt.measured.ratio_se + pred.sd * pred.sd);
  }
  const auto q = fit_quality(ys, ms);
  c.r_squared = q.r_squared;
  c.rmse = q.rmse;
  c.likelihood_evaluations = nll.evaluations;
  return c;
}

std::vector<RateFit> calibrate_per_rate(const Emulator& e, const Calibration& whole, const CalibrationOptions&) {
  std::vector<RateFit> fits;
  const std::string name = whole.names.front();
  const auto index = *e.input_index(name);
  std::vector<double> base(e.inputs().size());
  for (std::size_t k = 0; k < e.inputs().size(); ++k) {
    const auto& in = e.inputs()[k];
    if (whole.parameters.count(in.name))
      base[k] = whole.parameters.at(in.name).value;
    else if (whole.held.count(in.name))
      base[k] = whole.held.at(in.name);
  }
  const auto& range = e.inputs()[index];
  std::vector<std::size_t> fitted{index};
  for (const auto& pt : whole.points) {
    const std::vector<CalibratedPoint> one{pt};
    Likelihood nll(e, one, fitted, base);
    nll.set_variances({base[index]});
    constexpr int grid = 201;
    std::vector<double> values(grid), value_nll(grid);
    int best = 0;
    for (int g = 0; g < grid; ++g) {
      values[g] = range.low + (range.high - range.low) * g / (grid - 1);
      value_nll[g] = nll({values[g]});
      if (value_nll[g] < value_nll[best]) best = g;
    }
    // The 95 % likelihood-ratio interval: NLL within χ²₁(0.95)/2 = 1.92 of its minimum.
    int lo = best, hi = best;
    while (lo > 0 && value_nll[lo - 1] - value_nll[best] <= 1.92) --lo;
    while (hi < grid - 1 && value_nll[hi + 1] - value_nll[best] <= 1.92) ++hi;
    RateFit f;
    f.gamma_dot_per_s = pt.measured.gamma_dot_per_s;
    f.name = name;
    f.value = {values[best], values[lo], values[hi], (values[hi] - values[lo]) / (2 * 1.96)};
    f.at_bound = best == 0 || best == grid - 1;
    fits.push_back(f);
  }
  return fits;
}

nlohmann::json calibration_json(const Calibration& c) {
  nlohmann::json j;
  j["parameters"] = nlohmann::json::object();
  for (const auto& n : c.names) {
    const auto& p = c.parameters.at(n);
    j["parameters"][n] = {{"value", p.value}, {"ci95_low", p.ci95_low}, {"ci95_high", p.ci95_high}, {"sd", p.sd}};
  }
  j["held"] = c.held;
  nlohmann::json corr = nlohmann::json::object();
  for (std::size_t i = 0; i < c.names.size(); ++i)
    for (std::size_t k = 0; k < c.names.size(); ++k)
      corr[c.names[i]][c.names[k]] = c.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
  j["correlation"] = corr;
  j["r_squared"] = c.r_squared;
  j["rmse"] = c.rmse;
  j["chi2"] = c.chi2;
  j["points_used"] = c.points.size();
  j["points_outside_range"] = c.outside_range;
  j["interval_method"] = c.interval_method;
  if (!c.why_mcmc.empty()) j["why_mcmc"] = c.why_mcmc;
  j["warnings"] = c.warnings;
  j["points"] = nlohmann::json::array();
  for (const auto& p : c.points)
    j["points"].push_back({{"gamma_dot_per_s", p.measured.gamma_dot_per_s},
                           {"sigma_Pa", p.measured.sigma_Pa},
                           {"inertial_number", std::pow(10, p.log10_I)},
                           {"ratio", p.measured.ratio},
                           {"ratio_se", p.measured.ratio_se},
                           {"emulator_ratio", p.emulator_mean},
                           {"emulator_sd", p.emulator_sd}});
  return j;
}

nlohmann::json per_rate_json(const std::vector<RateFit>& fits) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& f : fits)
    j.push_back({{"gamma_dot_per_s", f.gamma_dot_per_s},
                 {"parameter", f.name},
                 {"value", f.value.value},
                 {"ci95_low", f.value.ci95_low},
                 {"ci95_high", f.value.ci95_high},
                 {"at_bound", f.at_bound}});
  return j;
}

}  // namespace rheo::emulator
