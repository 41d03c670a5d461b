#pragma once
// The statistical model every candidate is judged in. A visit's τ/σ is
//   y_i = a_c + b · s_i + Δ_i + u_f + e_i,
// s_i the simulated τ/σ at the visit (baseline.hpp; a candidate may move its rate or cap it),
// a_c + b s the calibration of what the simulation leaves free (one level per curve, one scale),
// Δ_i the candidate's additive term, u_f ~ N(0, τ_f²) the offset of the cell's fill f (a bed is
// prepared anew for each repetition and differs from fill to fill), e_i ~ N(0, se_i² + σ_r²) the
// visit's own scatter. Generalised least squares profiles a_c and b out exactly; the fill blocks
// are inverted by Sherman–Morrison, so a likelihood costs O(visits). When the simulated curves
// state their SEs, each simulated point's error is a further random effect shared by the visits
// that read it (a DEM strip's sampling noise is one number per point, not per visit).
//
// The bed height is a second observable when the curve gives its solid fraction: a bed of fixed
// mass has δ ∝ 1/φ (B10), so δ_i = L_f / (φ_sim,i − Δφ_i) + e_i, L_f one free level per fill
// (the grains poured and levelled), Δφ_i what a candidate takes off the simulated packing, and
// e_i ~ N(0, se_δ,i² + σ_δ²), σ_δ fixed by the baseline's own fit. A candidate that leaves the
// packing alone has the baseline's height likelihood, so it changes no comparison of τ/σ terms.
#include <cstddef>
#include <utility>
#include <vector>

#include "diagnose/baseline.hpp"
#include "diagnose/data.hpp"

namespace rheo::diagnose {

// What a candidate changes about the baseline prediction.
struct Prediction {
  std::vector<double> rate_factor;   // s_i is the curve at γ̇_i · rate_factor_i · speed_factor_i
  std::vector<double> speed_factor;  // the cell's true speed as a share of the recorded one (drive slip)
  std::vector<double> cap;           // ... and at most cap_i (raw curve units)
  std::vector<double> delta;         // Δ_i, added to the calibrated prediction
  std::vector<double> sim;           // set by candidates that compute s_i themselves (sim_given)
  std::vector<double> phi_shift;     // Δφ_i taken off the simulated solid fraction (bed height)
  bool sim_given = false;
  void reset(std::size_t n);
};

struct Noise {
  double sigma_r = 0.01;    // visit scatter beyond the window SE, in τ/σ
  double tau_fill = 0.005;  // SD of the fill offsets, in τ/σ
};

// A visit's bed height does not repeat better than this between visits of one fill (the LVDT's
// resolution, the lid's seating), whatever the window SE says [E].
inline constexpr double height_scatter_floor_mm = 0.003;

struct GlsFit {
  double loglik = 0;                // including the calibration slope's prior
  double chi2 = 0;                  // rᵀ Σ⁻¹ r of the used visits
  std::vector<double> level;        // a_c per curve
  double slope = 1;                 // b
  std::vector<double> fitted;       // a_c + b s_i + Δ_i for every visit (no fill offset)
  std::vector<double> fill_offset;  // best linear unbiased prediction of u_f from the used visits
  std::vector<double> sim;          // s_i as evaluated
  std::size_t used = 0;
  double loglik_height = 0;           // the bed-height part of loglik (0 when heights are not fitted)
  std::vector<double> height_fitted;  // δ̂_i with its fill's level, mm (empty when heights are not fitted)
};

// The calibration scale b has a weak prior N(1, 0.3²): a simulation that gets the rate
// dependence roughly right should keep it, and a flat curve leaves b otherwise undetermined.
inline constexpr double calibration_slope_prior_sd = 0.3;

class Model {
 public:
  Model(const VisitColumns& visits, const Baseline& baseline);

  // s_i for a prediction (rates moved, capped, or given).
  void simulated(const Prediction& p, std::vector<double>& s) const;
  // GLS over the visits with use[i] != 0.
  GlsFit fit(const Prediction& p, const Noise& noise, const std::vector<char>& use) const;

  const VisitColumns& visits() const { return v_; }
  const Baseline& baseline() const { return base_; }
  const std::vector<double>& nominal_sim() const { return nominal_; }
  // Whether the bed height is fitted (the curve gives φ at every point and every visit has δ).
  bool fits_heights() const { return heights_; }
  double height_scatter_mm() const { return height_scatter_mm_; }

 private:
  const VisitColumns& v_;
  const Baseline& base_;
  std::vector<double> nominal_;
  std::vector<int> curve_;
  std::vector<double> phi_;  // φ_sim at each visit's own rate
  bool heights_ = false;
  double height_scatter_mm_ = height_scatter_floor_mm;

  // The simulated points' own errors, when the curves state SEs: their variances, and per visit
  // the (effect, interpolation weight) pairs it reads.
  std::vector<double> point_var_;
  std::vector<std::vector<std::pair<int, double>>> reads_;

  double height_loglik(const Prediction& p, double scatter_mm, const std::vector<char>& use,
                       std::vector<double>* fitted) const;
  GlsFit fit_with_point_errors(const Prediction& p, const Noise& noise, const std::vector<char>& use) const;
};

}  // namespace rheo::diagnose
