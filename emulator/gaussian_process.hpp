#pragma once
// A Gaussian process regression on Eigen (Rasmussen & Williams 2006, "Gaussian Processes for
// Machine Learning", ch. 2 and 5): Matérn 5/2 covariance with one length scale per input (ARD),
// a known variance per training point (the DEM's blocked SE², added to the diagonal) plus a fitted
// nugget (the seed-to-seed scatter the SE does not see), hyperparameters by maximum marginal
// likelihood (NLopt L-BFGS on the analytic gradient, several starts).
//
// Inputs are used as given (the caller scales them, e.g. to [0, 1]); the outputs are centred and
// scaled to unit variance inside, so that the hyperparameter starts and bounds are generic.
#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rheo::emulator {

struct Hyperparameters {
  double signal_variance = 1;         // of the standardised output
  std::vector<double> length_scales;  // one per input column
  double nugget = 1e-6;               // variance of the standardised output, added to every diagonal
};

struct Prediction {
  double mean = 0;
  double sd = 0;  // SD of the latent mean (no nugget, no point variance)
};

struct FitOptions {
  int starts = 6;  // L-BFGS starts (the first from the data's spread, the others random)
  std::uint64_t seed = 1;
  double min_length = 0.02, max_length = 20;   // in the caller's input units
  double min_nugget = 1e-8, max_nugget = 1.0;  // standardised variance
  bool fit_nugget = true;                      // false: the nugget stays at its given value (noise-free tests)
  double fixed_nugget = 1e-10;
};

class GaussianProcess {
 public:
  GaussianProcess() = default;
  // x: n × d inputs, y: n outputs, point_variance: n known variances of y (may be zero).
  GaussianProcess(Eigen::MatrixXd x, Eigen::VectorXd y, Eigen::VectorXd point_variance);

  // Maximises the log marginal likelihood over (signal variance, length scales, nugget); returns
  // its value at the optimum. Leaves the process conditioned on the optimum.
  double fit(const FitOptions& options = {});
  // Conditions the process on given hyperparameters (e.g. read from a file).
  void set_hyperparameters(const Hyperparameters& h);

  // Log marginal likelihood of the standardised outputs at log-hyperparameters theta =
  // (log s², log l_1..l_d, log nugget); `gradient` (if not null) receives ∂/∂theta
  // (Rasmussen & Williams Eq. 5.9).
  double log_marginal_likelihood(const std::vector<double>& theta, std::vector<double>* gradient) const;

  Prediction predict(const double* x) const;   // mean and SD
  double predict_mean(const double* x) const;  // mean only (faster)
  // Leave-one-out mean and SD of training point i, in closed form (Rasmussen & Williams Eq. 5.12),
  // including its own noise variance in the SD (what a fresh DEM point would scatter by).
  Prediction leave_one_out(std::size_t i) const;

  const Hyperparameters& hyperparameters() const { return hyper_; }
  std::size_t inputs() const { return static_cast<std::size_t>(x_.cols()); }
  std::size_t size() const { return static_cast<std::size_t>(x_.rows()); }
  const Eigen::MatrixXd& x() const { return x_; }
  const Eigen::VectorXd& y() const { return y_; }
  const Eigen::VectorXd& point_variance() const { return point_variance_; }
  // Noise SD of one fresh observation in output units, beside its own point variance: √nugget.
  double nugget_sd() const { return std::sqrt(hyper_.nugget) * y_scale_; }
  double y_offset() const { return y_offset_; }
  double y_scale() const { return y_scale_; }

 private:
  double kernel(const double* a, const double* b) const;
  void condition();

  Eigen::MatrixXd x_;
  Eigen::VectorXd y_, point_variance_;
  double y_offset_ = 0, y_scale_ = 1;
  Eigen::VectorXd z_;     // standardised y
  Eigen::VectorXd zvar_;  // standardised point variances
  Hyperparameters hyper_;
  std::vector<double> inverse_length_;
  // Built from an empty matrix: Eigen's default LLT leaves its status unset, and moving a process
  // that was never fitted would read it (UBSan: invalid ComputationInfo).
  Eigen::LLT<Eigen::MatrixXd> cholesky_{Eigen::MatrixXd()};
  Eigen::VectorXd alpha_;              // K⁻¹ z
  mutable Eigen::MatrixXd k_inverse_;  // computed on the first leave-one-out
  std::vector<double> xrow_;           // inputs / length scales, row-major
};

}  // namespace rheo::emulator
