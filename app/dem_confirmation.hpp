#pragma once
// DEM confirmation of a diagnosis (`rheo diagnose ... --material FILE --confirm-dem`, README
// "Diagnosis"; issue 10 item 3): when the named effect has a contact part in the DEM, its fitted
// curve-level parameters are mapped to the part's parameters (stated, with the source of each
// relation), the DEM is run again with the part and without it at the recordings' normal
// stresses, moistures and rates (cached in the store like the diagnosis's own curve), and both
// curves are set against the recording, calibrated as the diagnosis calibrates its simulation.
// The DEM side lives here, in the app: diagnose/ does not link sim/.
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/diagnose_curves.hpp"
#include "diagnose/diagnosis.hpp"
#include "reduction/visits.hpp"
#include "store/store.hpp"

namespace rheo::app {

// One condition the DEM is run at: the logs recorded at about one normal stress and moisture.
struct DemLevel {
  double sigma_Pa = 0;
  std::optional<double> moisture_pct;
  std::vector<std::size_t> logs;
  double rate_low_per_s = 0, rate_high_per_s = 0;  // the visits' rates, mapped to sigma_Pa
};

// A fit of a simulated τ/σ to the recording: calibrated (a + b s, one level and one scale, the
// scale's prior N(1, 0.3²), each visit weighted by 1/(se² + σ_r²) with the diagnosis's σ_r), and
// raw (s itself).
struct DemFit {
  double rmse = 0, r_squared = 0, level = 0, scale = 1, rmse_raw = 0;
  std::vector<double> fitted;  // a + b s_i per visit
};

struct DemConfirmation {
  std::string effect;         // the diagnosis's named effect that was confirmed (or not)
  std::string part;           // its DEM contact part; empty when there is none
  std::string why_not;        // when no DEM was run: why
  nlohmann::json parameters;  // the part's parameters as run (name -> value, SI units in the names)
  std::string mapping;        // how they follow from the curve-level parameters, with sources
  std::vector<DemLevel> levels;
  DemFit before, after;                                   // the DEM without and with the part
  double curve_level_rmse_after = 0;                      // the diagnosis's own fit with the curve-level term
  double gap_closed = 0;                                  // (before − after) / (before − curve-level after)
  bool reproduces = false;                                // the part closes at least half of that gap
  std::vector<std::string> curve_sources;                 // store ids or hashes of the DEM curves
  std::string text;                                       // the paragraph
  std::vector<double> simulated_before, simulated_after;  // raw DEM τ/σ per visit
};

// Runs the confirmation for `d` (made from `visits`); `base` names the material file, the rig
// profile and the strip (particles, strip length, threads, rates per level, seed). Throws
// std::runtime_error naming the material file for bad input; a named effect without a DEM part
// returns a confirmation with `part` empty and `why_not` set, without running anything.
DemConfirmation confirm_with_dem(const diagnose::Diagnosis& d, const reduction::VisitTable& visits,
                                 const DemRequest& base, store::Store* db,
                                 const std::function<void(const std::string&)>& say);

// The JSON the issue names: {part, parameters, rmse_before, rmse_after, r_squared_before,
// r_squared_after, mapping, ...}.
nlohmann::json to_json(const DemConfirmation& c);

// The calibrated and raw fit of per-visit simulated values `s` to the visits (only `used` ones,
// all when empty); `visit_scatter_sd` is σ_r.
DemFit fit_dem_to_visits(const reduction::VisitTable& visits, const std::vector<double>& s,
                         const std::vector<char>& used, double visit_scatter_sd);

}  // namespace rheo::app
