#pragma once
// Fitting a model — the calibrated baseline alone, or with one or more candidate terms — by
// maximum likelihood (NLopt's BOBYQA from several starts inside the parameters' physical
// ranges), its BIC, its 95 % intervals (Laplace: the inverse Hessian of the log-likelihood), and
// its held-out error (leave one fill of the cell out, or interleaved folds when there are fewer
// than three fills).
#include <cstdint>
#include <vector>

#include "diagnose/candidate.hpp"
#include "diagnose/model.hpp"

namespace rheo::diagnose {

struct Term {
  const Candidate* candidate = nullptr;
  std::size_t variant = 0;
};

struct ModelFit {
  std::vector<Term> terms;
  std::vector<ParameterSpec> specs;  // of all terms, in order
  std::vector<double> theta;         // physical units
  std::vector<double> ci_low, ci_high;
  Noise noise;
  GlsFit gls;
  double loglik = -1e300;
  int parameters = 0;  // every fitted number: levels, slope, noise, θ
  double bic = 1e300;
  double heldout_rmse = 0;
  bool heldout_done = false;
};

struct FitOptions {
  std::uint64_t seed = 1;
  int max_evaluations = 600;
  int extra_starts = -1;  // -1: by the number of parameters
};

// `start` (physical θ, and noise) is tried first when given.
ModelFit fit_model(const Model& model, const std::vector<Term>& terms, const std::vector<char>& use,
                   const FitOptions& options, const ModelFit* start = nullptr);

// Fills ci_low/ci_high of `fit` (over all visits in `use`).
void laplace_intervals(const Model& model, ModelFit& fit, const std::vector<char>& use);

// The folds used for held-out error: each a list of visit indices.
std::vector<std::vector<std::size_t>> heldout_folds(const VisitColumns& v, const std::vector<char>& use);
// Five folds of visits interleaved along the rate within each log (every fill keeps visits to
// train on).
std::vector<std::vector<std::size_t>> interleaved_folds(const VisitColumns& v, const std::vector<char>& use);
// Root-mean-square error of τ/σ on the held-out visits, each fold refitted from `full`.
double heldout_rmse(const Model& model, const ModelFit& full, const std::vector<std::vector<std::size_t>>& folds,
                    const std::vector<char>& use, const FitOptions& options);

// Root-mean-square error of the bed height on the held-out visits (mm), each fold refitted from
// `full`; the fold's fills keep their levels from their other visits. Infinity when heights are
// not fitted or too few visits could be predicted.
double height_heldout_rmse(const Model& model, const ModelFit& full, const std::vector<std::vector<std::size_t>>& folds,
                           const std::vector<char>& use, const FitOptions& options);

// The prediction of a fitted model (terms applied to the baseline).
void predict(const Model& model, const std::vector<Term>& terms, const std::vector<double>& theta, Prediction& p);

}  // namespace rheo::diagnose
