#include "diagnose/model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace rheo::diagnose {

namespace {

// Given G = [X y]ᵀ V⁻¹ [X y] (levels, slope, then the data column) and log|V|: the levels a_c and
// the slope b by GLS with the slope's prior, the log-likelihood, χ² and the fitted values.
void profile_out_calibration(const Eigen::MatrixXd& G, double logdet, std::size_t used, std::size_t C,
                             const std::vector<int>& curve, const Prediction& p, GlsFit& out) {
  const auto Ki = static_cast<Eigen::Index>(C + 1);
  Eigen::MatrixXd A = G.topLeftCorner(Ki, Ki);
  Eigen::VectorXd rhs = G.col(Ki).head(Ki);
  const double prior_w = 1.0 / (calibration_slope_prior_sd * calibration_slope_prior_sd);
  A(Ki - 1, Ki - 1) += prior_w;
  rhs(Ki - 1) += prior_w * 1.0;
  for (Eigen::Index k = 0; k < Ki - 1; ++k) A(k, k) += 1e-12;  // a curve no used visit refers to
  const Eigen::VectorXd beta = A.ldlt().solve(rhs);
  const double quad = G(Ki, Ki) - 2 * beta.dot(G.col(Ki).head(Ki)) + beta.dot(G.topLeftCorner(Ki, Ki) * beta);
  const double prior = prior_w * (beta(Ki - 1) - 1.0) * (beta(Ki - 1) - 1.0);
  out.loglik = -0.5 * (quad + logdet + static_cast<double>(used) * std::log(2 * std::numbers::pi)) - 0.5 * prior;
  out.chi2 = quad;
  out.level.assign(C, 0.0);
  for (std::size_t k = 0; k < C; ++k) out.level[k] = beta(static_cast<Eigen::Index>(k));
  out.slope = beta(Ki - 1);
  const std::size_t n = out.sim.size();
  out.fitted.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.fitted[i] = out.level[curve[i]] + out.slope * out.sim[i] + p.delta[i];
}

}  // namespace

void Prediction::reset(std::size_t n) {
  rate_factor.assign(n, 1.0);
  speed_factor.assign(n, 1.0);
  cap.assign(n, std::numeric_limits<double>::infinity());
  delta.assign(n, 0.0);
  phi_shift.assign(n, 0.0);
  sim.clear();
  sim_given = false;
}

Model::Model(const VisitColumns& visits, const Baseline& baseline) : v_(visits), base_(baseline) {
  nominal_.resize(v_.size());
  curve_.resize(v_.size());
  for (std::size_t i = 0; i < v_.size(); ++i) {
    nominal_[i] = base_.ratio_at(i, v_.gamma_dot_per_s[i]);
    curve_[i] = static_cast<int>(base_.curve_index(i));
  }
  // The simulated points with an SE become random effects of the fit (see fit_with_point_errors).
  const auto se = base_.point_se();
  std::vector<int> effect_of_point(se.size(), -1);
  for (std::size_t k = 0; k < se.size(); ++k) {
    if (!(se[k] > 0)) continue;
    effect_of_point[k] = static_cast<int>(point_var_.size());
    point_var_.push_back(se[k] * se[k]);
  }
  if (!point_var_.empty()) {
    reads_.resize(v_.size());
    for (std::size_t i = 0; i < v_.size(); ++i)
      for (const auto& [point, weight] : base_.points_read(i, v_.gamma_dot_per_s[i]))
        if (effect_of_point[point] >= 0 && weight > 0) reads_[i].push_back({effect_of_point[point], weight});
  }
  heights_ = base_.has_solid_fraction() && v_.delta_se_mm.size() == v_.size() && v_.size() > 0;
  if (heights_) {
    phi_.resize(v_.size());
    for (std::size_t i = 0; i < v_.size(); ++i) {
      phi_[i] = base_.solid_fraction_at(i, v_.gamma_dot_per_s[i]);
      if (!(phi_[i] > 0) || !(v_.delta_mm[i] > 0)) heights_ = false;
    }
  }
  if (heights_) {
    // σ_δ by maximum likelihood of the baseline heights (a golden-section search in log σ_δ),
    // never below the floor; held for every candidate.
    Prediction p;
    p.reset(v_.size());
    const std::vector<char> all(v_.size(), 1);
    double lo = std::log(height_scatter_floor_mm), hi = std::log(1.0);
    const double g = 0.5 * (3 - std::sqrt(5.0));
    for (int k = 0; k < 60; ++k) {
      const double a = lo + g * (hi - lo), b = hi - g * (hi - lo);
      if (height_loglik(p, std::exp(a), all, nullptr) > height_loglik(p, std::exp(b), all, nullptr))
        hi = b;
      else
        lo = a;
    }
    height_scatter_mm_ = std::exp(0.5 * (lo + hi));
  }
}

double Model::height_loglik(const Prediction& p, double scatter_mm, const std::vector<char>& use,
                            std::vector<double>* fitted) const {
  // Per fill, the level L_f by weighted least squares: L_f = Σ w δ g / Σ w g², g = 1/(φ − Δφ).
  const std::size_t n = v_.size();
  std::vector<double> swdg(v_.fills, 0.0), swgg(v_.fills, 0.0);
  std::vector<double> g(n), w(n);
  const double s2 = scatter_mm * scatter_mm;
  for (std::size_t i = 0; i < n; ++i) {
    // A drive that slips turns the whole bed slower than recorded, and the bed packs as it does at
    // the speed it really has (B10; catalogue C11): its height follows the true rate. (A rate
    // factor is a shear band's or a slipping wall's rate, not the bulk's, and leaves it.)
    const bool slipped = !p.speed_factor.empty() && p.speed_factor[i] != 1.0;
    const double phi_sim = slipped ? base_.solid_fraction_at(i, v_.gamma_dot_per_s[i] * p.speed_factor[i]) : phi_[i];
    const double phi = std::max(phi_sim - (p.phi_shift.empty() ? 0.0 : p.phi_shift[i]), 0.05);
    g[i] = 1.0 / phi;
    w[i] = 1.0 / (v_.delta_se_mm[i] * v_.delta_se_mm[i] + s2);
    if (!use[i]) continue;
    const auto f = static_cast<std::size_t>(v_.fill[i]);
    swdg[f] += w[i] * v_.delta_mm[i] * g[i];
    swgg[f] += w[i] * g[i] * g[i];
  }
  double ll = 0;
  if (fitted) fitted->assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto f = static_cast<std::size_t>(v_.fill[i]);
    const double level = swgg[f] > 0 ? swdg[f] / swgg[f] : 0.0;
    if (fitted) (*fitted)[i] = level * g[i];
    if (!use[i]) continue;
    const double r = v_.delta_mm[i] - level * g[i];
    ll += -0.5 * (w[i] * r * r - std::log(w[i]) + std::log(2 * std::numbers::pi));
  }
  return ll;
}

void Model::simulated(const Prediction& p, std::vector<double>& s) const {
  const std::size_t n = v_.size();
  s.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double x;
    if (p.sim_given) {
      x = p.sim[i];
    } else if (const double f = p.rate_factor[i] * p.speed_factor[i]; f == 1.0) {
      x = nominal_[i];
    } else {
      x = base_.ratio_at(i, v_.gamma_dot_per_s[i] * f);
    }
    s[i] = std::min(x, p.cap[i]);
  }
}

GlsFit Model::fit(const Prediction& p, const Noise& noise, const std::vector<char>& use) const {
  if (!point_var_.empty()) return fit_with_point_errors(p, noise, use);
  const std::size_t n = v_.size();
  const std::size_t C = base_.curves();
  const std::size_t K = C + 1;  // levels + slope
  GlsFit out;
  simulated(p, out.sim);

  // Per fill: sums over its used visits of w, w·m, and w·m mᵀ, with m = (X row, z).
  const std::size_t M = K + 1;
  std::vector<double> S(v_.fills, 0.0);
  std::vector<Eigen::VectorXd> wm(v_.fills, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(M)));
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(M), static_cast<Eigen::Index>(M));
  double logdet = 0;
  const double tau2 = noise.tau_fill * noise.tau_fill;
  const double sr2 = noise.sigma_r * noise.sigma_r;
  Eigen::VectorXd m(static_cast<Eigen::Index>(M));
  std::size_t used = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use[i]) continue;
    ++used;
    const double d = v_.ratio_se[i] * v_.ratio_se[i] + sr2;
    const double w = 1.0 / d;
    logdet += std::log(d);
    m.setZero();
    m(curve_[i]) = 1.0;
    m(static_cast<Eigen::Index>(C)) = out.sim[i];
    m(static_cast<Eigen::Index>(K)) = v_.ratio[i] - p.delta[i];
    G.noalias() += w * m * m.transpose();
    const auto f = static_cast<std::size_t>(v_.fill[i]);
    S[f] += w;
    wm[f] += w * m;
  }
  std::vector<double> c(v_.fills, 0.0);
  for (std::size_t f = 0; f < v_.fills; ++f) {
    if (S[f] == 0) continue;
    c[f] = tau2 / (1 + tau2 * S[f]);
    logdet += std::log1p(tau2 * S[f]);
    G.noalias() -= c[f] * wm[f] * wm[f].transpose();
  }
  profile_out_calibration(G, logdet, used, C, curve_, p, out);
  // Fill offsets: u_f = τ² wᵀr / (1 + τ² S) over the used visits of the fill.
  out.fill_offset.assign(v_.fills, 0.0);
  std::vector<double> wr(v_.fills, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!use[i]) continue;
    const double d = v_.ratio_se[i] * v_.ratio_se[i] + sr2;
    wr[static_cast<std::size_t>(v_.fill[i])] += (v_.ratio[i] - out.fitted[i]) / d;
  }
  for (std::size_t f = 0; f < v_.fills; ++f) out.fill_offset[f] = c[f] * wr[f];
  out.used = used;
  if (heights_) {
    out.loglik_height = height_loglik(p, height_scatter_mm_, use, &out.height_fitted);
    out.loglik += out.loglik_height;
  }
  return out;
}

GlsFit Model::fit_with_point_errors(const Prediction& p, const Noise& noise, const std::vector<char>& use) const {
  // The same model with a second kind of random effect: each simulated point's own error ε_p ~
  // N(0, se_p²), read by visit i with its interpolation weight (b ≈ 1 is taken for the scale it
  // enters with). With U the visits' loadings on the q = fills + points effects and Γ their
  // variances, V = D + U Γ Uᵀ and, by Woodbury (Henderson's mixed-model equations),
  //   V⁻¹ = D⁻¹ − D⁻¹U (Γ⁻¹ + UᵀD⁻¹U)⁻¹ UᵀD⁻¹,  log|V| = log|D| + log|Γ| + log|Γ⁻¹ + UᵀD⁻¹U|.
  // With the fills alone it is the Sherman–Morrison fit above.
  const std::size_t n = v_.size();
  const std::size_t C = base_.curves();
  const std::size_t K = C + 1;
  const std::size_t M = K + 1;
  GlsFit out;
  simulated(p, out.sim);
  const double tau2 = noise.tau_fill * noise.tau_fill;
  const double sr2 = noise.sigma_r * noise.sigma_r;
  const bool fills = tau2 > 1e-14;
  const std::size_t F = fills ? v_.fills : 0;
  const std::size_t q = F + point_var_.size();
  const auto Mi = static_cast<Eigen::Index>(M), qi = static_cast<Eigen::Index>(q);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(Mi, Mi);
  Eigen::MatrixXd UtDU = Eigen::MatrixXd::Zero(qi, qi);
  Eigen::MatrixXd UtDm = Eigen::MatrixXd::Zero(qi, Mi);
  Eigen::VectorXd m(Mi);
  double logdet = 0;
  std::size_t used = 0;
  std::vector<std::pair<Eigen::Index, double>> loads;
  auto loadings = [&](std::size_t i) {
    loads.clear();
    if (fills) loads.push_back({static_cast<Eigen::Index>(v_.fill[i]), 1.0});
    for (const auto& [effect, weight] : reads_[i]) loads.push_back({static_cast<Eigen::Index>(F) + effect, weight});
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!use[i]) continue;
    ++used;
    const double d = v_.ratio_se[i] * v_.ratio_se[i] + sr2;
    const double w = 1.0 / d;
    logdet += std::log(d);
    m.setZero();
    m(curve_[i]) = 1.0;
    m(static_cast<Eigen::Index>(C)) = out.sim[i];
    m(static_cast<Eigen::Index>(K)) = v_.ratio[i] - p.delta[i];
    G.noalias() += w * m * m.transpose();
    loadings(i);
    for (const auto& [a, ca] : loads) {
      UtDm.row(a) += w * ca * m.transpose();
      for (const auto& [b, cb] : loads) UtDU(a, b) += w * ca * cb;
    }
  }
  Eigen::MatrixXd H = UtDU;  // Γ⁻¹ + UᵀD⁻¹U
  for (std::size_t f = 0; f < F; ++f) {
    H(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(f)) += 1 / tau2;
    logdet += std::log(tau2);
  }
  for (std::size_t k = 0; k < point_var_.size(); ++k) {
    const auto j = static_cast<Eigen::Index>(F + k);
    H(j, j) += 1 / point_var_[k];
    logdet += std::log(point_var_[k]);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(H);
  const Eigen::MatrixXd L = llt.matrixL();
  for (Eigen::Index j = 0; j < qi; ++j) logdet += 2 * std::log(L(j, j));
  G.noalias() -= UtDm.transpose() * llt.solve(UtDm);

  profile_out_calibration(G, logdet, used, C, curve_, p, out);
  // The effects' best linear unbiased predictions, (Γ⁻¹ + UᵀD⁻¹U)⁻¹ UᵀD⁻¹ r; the fills' are kept.
  Eigen::VectorXd Utr = Eigen::VectorXd::Zero(qi);
  for (std::size_t i = 0; i < n; ++i) {
    if (!use[i]) continue;
    const double w = 1.0 / (v_.ratio_se[i] * v_.ratio_se[i] + sr2);
    loadings(i);
    for (const auto& [a, ca] : loads) Utr(a) += w * ca * (v_.ratio[i] - out.fitted[i]);
  }
  const Eigen::VectorXd effects = llt.solve(Utr);
  out.fill_offset.assign(v_.fills, 0.0);
  for (std::size_t f = 0; f < F; ++f) out.fill_offset[f] = effects(static_cast<Eigen::Index>(f));
  out.used = used;
  if (heights_) {
    out.loglik_height = height_loglik(p, height_scatter_mm_, use, &out.height_fitted);
    out.loglik += out.loglik_height;
  }
  return out;
}

}  // namespace rheo::diagnose
