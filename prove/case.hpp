#pragma once
// Concealed-effect cases: small experiments a lab would run (1-3 force logs: a σ series, two bed
// heights, a moisture series, up-down sweeps with a repeated reference speed, ...) recorded from a
// simulated curve with one physical effect hidden in the bed, the drive, the seal or the
// transducers, or none. The truth (which effect, how large, whether the design can tell it from
// its look-alikes) is kept apart from the logs: write_case puts it in truth.json, which a
// diagnosis must never read. Made without the diagnosis's candidate models (diagnose/).
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "forcelog/force_log.hpp"
#include "profile/rig_profile.hpp"
#include "prove/curve.hpp"

namespace rheo::prove {

// What to make: the hidden effect (an id of docs/reference/physics-catalogue.md, or "none"),
// its size in the units of that effect's size parameter (effect_info(id)), the design by name
// (design_names()), and the seed every other random choice of the case follows from.
struct CaseSpec {
  std::string effect = "none";
  double size = 0;
  std::string design = "standard";
  std::uint64_t seed = 1;
  // When set, `size` is only a quantile carrier: make_case finds the effect's detection limit on
  // this case's design and curve (the smallest size whose footprint exceeds what noise and
  // calibration hide) and draws the size log-uniformly from there to the range's top, by the
  // quantile `size` has in [size_min, size_max]. An effect invisible even at the top keeps the
  // drawn size (its right answer is then `none`).
  bool above_detection_limit = false;
};

// One acceptable answer of a diagnosis: verdict "none" | "effect" | "unidentifiable", naming
// `effect` ("" for none).
struct ExpectedVerdict {
  std::string verdict;
  std::string effect;
};

struct Truth {
  std::string effect = "none";
  double size = 0;
  std::string size_parameter;    // the physical main parameter, e.g. "cohesion_Pa"
  std::string size_unit;         // e.g. "Pa"
  bool identifiable = true;      // design_separates && detectable
  bool design_separates = true;  // the design is the one that tells the effect from its look-alikes
  // At this size, the footprint differs from the best mimic each look-alike makes by λ ≥ 25.
  bool separated = true;
  std::string closest_look_alike;
  double separation_noncentrality = 0;
  bool detectable = true;      // the effect's signal (below) is above what noise and calibration hide
  double detection_limit = 0;  // the smallest detectable size on this design (0: not searched; size_max: none)
  // Largest change the effect makes to a visit's reduced τ/σ (one work segment with its tare),
  // noise-free, after the best calibration ratio·b + a (b in 0.8-1.3) over all the case's
  // visits; and to a visit's bed height.
  double signal_ratio = 0;
  double signal_noncentrality = 0;        // λ = Σ(r/σ_visit)² of the footprint beyond calibration and fill levels
  double signal_noncentrality_delta = 0;  // the bed heights' share of λ
  double visit_noise_ratio = 0, visit_noise_delta_mm = 0;  // the design's visit noise σ_visit
  double signal_ratio_raw = 0;                             // the same before calibration
  double signal_delta_mm = 0;
  std::string design;       // design name
  std::string design_text;  // what was run, in a lab's words, and why it does or does not separate
  std::vector<ExpectedVerdict> expected;
  std::vector<std::string> confusable_with;  // the look-alikes under this design (incl. the effect)
  std::map<std::string, double> parameters;  // every physical parameter of the hidden effect
  double calibration_offset = 0;             // a in ratio·b + a (not physics: 2D DEM vs 3D level)
  double calibration_gain = 1;               // b
  std::vector<std::string> outlier_visits;   // "log2 rep 1 75 rpm": visits given a lump on purpose
  std::uint64_t seed = 0;
};

struct Case {
  CaseSpec spec;
  Truth truth;
  std::vector<forcelog::ForceLog> logs;  // log1, log2, ... in design order
  std::string curve_source;              // the simulated curve the bed followed
};

// Size parameter and log-uniform range of each effect, and its mechanism in one line.
struct EffectInfo {
  std::string id;
  std::string size_parameter;
  std::string unit;
  double size_min = 0, size_max = 0;  // drawn log-uniformly between these
  std::string identifying_design;     // the design that separates it from its look-alikes
  std::string blind_design;           // a design that does not ("" when every design does)
  // What it is confused with under the blind design, and what may still mimic it under the
  // identifying one at a small size (searched by closest_look_alike): the catalogue key's rows.
  std::vector<std::string> look_alikes;
  std::string mechanism;
};

// The 17 effect ids of the physics catalogue, in its order.
const std::vector<EffectInfo>& effect_catalogue();
// Throws std::invalid_argument naming the id for an unknown one.
const EffectInfo& effect_info(const std::string& id);
// Every design make_case knows, by name.
const std::vector<std::string>& design_names();

// n cases from `seed`: at least 20 % (and at least one) null cases, the rest cycling through
// `effects` (every catalogue id when empty; "none" in it is allowed and ignored), each with a
// log-uniform size over its range and, four times in five, the design that identifies it.
std::vector<CaseSpec> draw_cases(int n, std::uint64_t seed, const std::vector<std::string>& effects = {});

// Records the case's logs on `rig` with the bed following `curve`. Deterministic in `spec`.
// Throws std::invalid_argument for an unknown effect or design or a size outside (0, ∞).
Case make_case(const CaseSpec& spec, const BedCurve& curve, const profile::RigProfile& rig);

// Writes dir/log1.csv, log2.csv, ... (rheo-forcelog/1), dir/case.json (what a diagnosis may
// read: the logs, the rig, the curve's source) and, apart, dir/truth.json. Creates dir.
void write_case(const Case& c, const std::filesystem::path& dir);

nlohmann::json to_json(const CaseSpec& spec);
nlohmann::json to_json(const Truth& truth);
Truth truth_from_json(const nlohmann::json& j);

}  // namespace rheo::prove
