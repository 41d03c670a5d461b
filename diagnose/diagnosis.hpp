#pragma once
// The diagnosis: where a recording and the simulation part, which left-out physics explains it,
// the fitted model with its uncertainty, and the fit before and after (README, "Diagnosis").
//   visits + simulated curves -> calibrated baseline -> residuals -> locate -> every candidate
//   effect fitted -> selection by ΔBIC and held-out error -> verdict none | effect | unidentifiable
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "reduction/visits.hpp"

namespace rheo::diagnose {

// One point of a simulated curve (rheo simulate --json) at the curve's normal stress.
struct SimulatedPoint {
  double gamma_dot_per_s = 0;
  double ratio = 0;
  double ratio_se = 0;        // 0 when the curve has no standard errors
  double solid_fraction = 0;  // 0 when unknown
};

struct SimulatedCurve {
  std::string source;                  // file, or "dem run <hash>"
  double sigma_Pa = 0;                 // the normal stress the curve was simulated at
  std::optional<double> moisture_pct;  // the material's moisture, when the curve says
  double particle_d_mm = 0;            // grain size and density, for the inertial number (0 = unknown)
  double particle_density_kg_m3 = 0;
  std::vector<SimulatedPoint> points;  // sorted by rate
};

struct DiagnosisInput {
  reduction::VisitTable visits;
  std::vector<SimulatedCurve> curves;     // one for all logs, or one per log (matched by moisture)
  std::vector<profile::RigProfile> rigs;  // one per log
  std::vector<std::string> log_sources;
  std::map<std::string, std::string> log_metadata_moisture_after;  // log source -> moisture_after_pct
  std::uint64_t seed = 1;                                          // multi-start seed
};

struct FitSummary {
  // rmse and r_squared leave each fill's own offset out, so a mismatch the offsets absorbed still
  // counts; rmse_with_fill_offsets includes them (what the model claims for the visits it saw):
  // an effect that explains structure within fills lowers it and may raise rmse.
  double rmse = 0, rmse_with_fill_offsets = 0, r_squared = 0, chi2_red = 0, bic = 0, heldout_rmse = 0;
};

struct ParameterEstimate {
  double value = 0, ci95_low = 0, ci95_high = 0;
  std::string unit;
};

struct CandidateResult {
  std::string id;
  bool constrained = true;  // false: the data cannot constrain it (see `why_not`)
  std::string why_not;
  double delta_bic = 0;            // candidate BIC - baseline BIC (negative: better)
  double heldout_rmse = 0;         // τ/σ with whole fills left out
  double visit_heldout_rmse = 0;   // ... with visits left out within their fills
  double heldout_share = 1;        // its best held-out error as a share of the baseline's (heights too)
  double footprint = 0;            // RMS change it makes to the calibrated prediction, τ/σ
  double height_footprint_mm = 0;  // ... and to the predicted bed height, mm (0 when heights are not fitted)
  double speed_footprint = 0;      // ... and to the shear rate the visits are read at (RMS relative change)
  double height_heldout_mm = 0;    // held-out RMSE of the bed height (visits left out within fills), mm
  bool supported = false;          // earned its place (ΔBIC, held-out error, footprint)
  std::map<std::string, double> parameters;
};

struct Mismatch {
  std::string axis;         // "gamma_dot_per_s", "n_rpm", "sigma_Pa", "elapsed_s", ...
  double from = 0, to = 0;  // range on that axis where the residual sits
  double size = 0;          // mean residual of τ/σ there
  double p_value = 1;       // of structure along that axis
  std::string text;
};

struct Diagnosis {
  std::string verdict;               // "none" | "effect" | "unidentifiable"
  std::vector<std::string> effects;  // best first; empty for none
  std::optional<Mismatch> mismatch;
  FitSummary fit_before, fit_after;
  std::map<std::string, ParameterEstimate> parameters;
  std::vector<CandidateResult> candidates;
  std::string separating_measurement;  // when unidentifiable
  nlohmann::json baseline;             // how the simulation was mapped and calibrated
  std::string text;                    // a paragraph a lab scientist can read
  // For figures: per visit, measured, baseline and extended predictions, the rate, the log, and
  // the value on the mismatch's axis (the rate when there is no mismatch).
  std::vector<double> measured, predicted_before, predicted_after;
  std::vector<double> visit_gamma_dot_per_s, visit_axis;
  std::vector<int> visit_log;
  std::vector<char> visit_used;  // false: left out as an outlier
  std::string axis_label = "γ̇ (1/s)";
};

// Throws std::runtime_error naming the file for bad input (logs of different rigs, a curve that
// does not cover the recorded rates after mapping, no work visits).
Diagnosis diagnose(const DiagnosisInput& input);

nlohmann::json to_json(const Diagnosis& d);

// Parses `rheo simulate --json` output, points sorted by rate; `source` names the file in errors.
SimulatedCurve simulated_curve_from_json(const nlohmann::json& j, const std::string& source);

}  // namespace rheo::diagnose
