#pragma once
// Blind scoring of a diagnosis against the truth of concealed-effect cases. A diagnosis is taken
// as the JSON of diagnose::to_json (diagnose/diagnosis.hpp): `verdict` ("none" | "effect" |
// "unidentifiable"), `effects` (best first) and `parameters` (name -> {value, ...} or a number).
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "prove/case.hpp"

namespace rheo::prove {

struct CaseScore {
  std::string effect;  // the truth
  double size = 0;
  bool identifiable = true;
  bool detectable = true;  // the effect's footprint reaches the detection limit (case.hpp)
  std::string verdict;     // the diagnosis
  std::vector<std::string> effects;
  std::string named;  // confusion-matrix column: "none", "unidentifiable" or the first effect
  bool right = false;
  bool acceptable = false;  // the answer is one of the truth's expected verdicts (e.g. none on an undetectable effect)
  double signal_ratio = 0;  // the truth's footprint of the effect on τ/σ
  std::optional<double> estimate;        // the diagnosis's value of the truth's size parameter
  std::optional<double> relative_error;  // |estimate − size| / size
};

// Right: the first named effect is the truth (verdict "effect"); or "unidentifiable" naming the
// truth where the truth says the design cannot identify it; or "none" on a null case, or on an
// effect that stays below the detection limit (the data cannot tell, and saying so is right).
CaseScore score_case(const Truth& truth, const nlohmann::json& diagnosis);

// The whole table as JSON: accuracy, null_cases, null_none_rate, confusion (true effect ->
// named -> count), per_effect (cases, right, rate, and by size tercile of the effect's range),
// parameter errors, and cases (effect, size, identifiable, verdict, effects, named, right,
// estimate, relative_error). Throws std::invalid_argument when the lengths differ.
nlohmann::json score(const std::vector<Truth>& truths, const std::vector<nlohmann::json>& diagnoses);

// The same, with the diagnosis run by `diagnose_case` on each case (wired to rheo diagnose later).
using DiagnoseCase = std::function<nlohmann::json(const Case&)>;
nlohmann::json score_cases(const std::vector<Case>& cases, const DiagnoseCase& diagnose_case);

}  // namespace rheo::prove
