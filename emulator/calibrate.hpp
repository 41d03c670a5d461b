#pragma once
// Material parameters fitted to a measured τ/σ(γ̇) curve through the emulator: maximum likelihood
// with each point's variance = its measured SE² + the emulator's predictive variance at the
// optimum (plug-in weights renewed over three rounds, so that the fit neither trusts the emulator
// where it is unsure nor is drawn there), 95 % intervals from the Laplace approximation
// (the inverse Hessian of the negative log likelihood), or from a Metropolis chain under flat
// priors over the design's range when the Laplace approximation is poor (the optimum on a bound,
// or a Hessian that is not positive definite). A measured rate is put on the emulator's axis by its
// inertial number I = γ̇ d √(ρ_p/σ_n) (GDR MiDi 2004), i.e. γ̇ ↦ γ̇ √(σ_sim/σ_n) on a curve made at σ_sim.
#include <Eigen/Dense>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "emulator/emulator.hpp"

namespace rheo::emulator {

struct MeasuredPoint {
  double gamma_dot_per_s = 0;
  double sigma_Pa = 0;
  double ratio = 0;
  double ratio_se = 0;  // standard error of the measured mean τ/σ
};

struct CalibrationOptions {
  std::vector<std::string> free;        // empty: every free parameter of the emulator
  std::map<std::string, double> fixed;  // the emulator's other free parameters (default: mid-range)
  int starts = 8;
  std::uint64_t seed = 1;
  double trade_off_correlation = 0.9;  // |ρ| above which two parameters are said to trade off
  int mcmc_steps = 20000;
};

struct ParameterInterval {
  double value = 0, ci95_low = 0, ci95_high = 0, sd = 0;
};

struct CalibratedPoint {
  MeasuredPoint measured;
  double log10_I = 0;
  double emulator_mean = 0, emulator_sd = 0;
};

struct Calibration {
  std::vector<std::string> names;  // fitted parameters, in order
  std::map<std::string, ParameterInterval> parameters;
  std::map<std::string, double> held;  // parameters not fitted, at their value
  Eigen::MatrixXd correlation;
  std::vector<std::string> warnings;  // plain sentences (trade-offs, bounds, outside points)
  std::string interval_method;        // "laplace" or "mcmc"
  std::string why_mcmc;
  double r_squared = 0, rmse = 0, chi2 = 0, negative_log_likelihood = 0;
  std::vector<CalibratedPoint> points;  // inside the emulator's I range
  std::size_t outside_range = 0;        // measured points outside it (left out)
  std::size_t likelihood_evaluations = 0;
};

// One speed on its own: the first fitted parameter with the others held at the whole-curve fit,
// its interval by the likelihood ratio (ΔNLL = 1.92) on a grid over the design's range.
struct RateFit {
  double gamma_dot_per_s = 0;
  std::string name;
  ParameterInterval value;
  bool at_bound = false;
};

Calibration calibrate(const Emulator& emulator, const std::vector<MeasuredPoint>& measured,
                      const CalibrationOptions& options = {});
std::vector<RateFit> calibrate_per_rate(const Emulator& emulator, const Calibration& whole,
                                        const CalibrationOptions& options = {});

// R² = 1 - SS_res/SS_tot and RMSE = √(SS_res/n) of τ/σ, as the paper reports its fits.
struct FitQuality {
  double r_squared = 0, rmse = 0;
};
FitQuality fit_quality(const std::vector<double>& measured, const std::vector<double>& predicted);

nlohmann::json calibration_json(const Calibration& c);
nlohmann::json per_rate_json(const std::vector<RateFit>& fits);

}  // namespace rheo::emulator
