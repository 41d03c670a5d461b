#pragma once
// A candidate effect: one entry of the physics catalogue (its ids are the effect ids of README,
// "Diagnosis") as a small self-describing part, like the DEM's contact parts. It names itself, states its
// parameters with physical ranges, says when the data cannot constrain it, and turns the
// baseline into a prediction for every visit. The selector knows none of them by name.
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "diagnose/model.hpp"

namespace rheo::diagnose {

struct ParameterSpec {
  std::string name;  // "cohesion_Pa"
  std::string unit;  // "Pa"
  double low = 0, high = 1;
  bool log_scale = false;
};

// A variant of a candidate is one parameterisation of its law (e.g. static cohesion, and
// cohesion lost above a rate); each is fitted and the better by BIC stands for the candidate.
struct Variant {
  std::string name;
  std::vector<ParameterSpec> parameters;
};

class Candidate {
 public:
  virtual ~Candidate() = default;
  virtual std::string id() const = 0;
  virtual std::string catalogue_entry() const = 0;         // "A1"
  virtual std::string signature() const = 0;               // how it shows in the data, one sentence
  virtual std::string separating_measurement() const = 0;  // what would tell it from its look-alikes
  // The measurement that separates it, as a change to the test plan (run/plan.hpp keys), used by
  // --suggest-plan: "sigma_series", "bed_heights", "repeat_reference", "temperature", "tare_every_speed".
  virtual std::string separating_plan() const = 0;
  // Parameterisations; ranges may depend on the data (the recorded rate range).
  virtual std::vector<Variant> variants(const VisitColumns& v) const = 0;
  // The candidates these data cannot tell from this one, by the design (physics catalogue §0b):
  // e.g. cohesion's 1/σ scaling is invisible at one normal stress. When one of them is also
  // supported, the verdict is `unidentifiable`, whichever fits a little better.
  virtual std::vector<std::string> look_alikes(const VisitColumns& v) const = 0;
  // Why these data cannot constrain it (a channel missing, a design that hides it), or nothing.
  virtual std::optional<std::string> cannot_constrain(const VisitColumns& v) const = 0;
  // Adds the effect of `theta` (physical units, in the order of the variant's parameters) to `p`.
  virtual void apply(const VisitColumns& v, const Baseline& b, std::size_t variant, std::span<const double> theta,
                     Prediction& p) const = 0;
  // The fitted parameters stated physically, for the report.
  virtual std::string describe(std::size_t variant, std::span<const double> theta,
                               std::span<const double> half_width) const = 0;
};

using CandidatePtr = std::unique_ptr<const Candidate>;

// Every registered candidate, in registry order (catalogue order).
const std::vector<CandidatePtr>& candidates();
const Candidate* find_candidate(const std::string& id);
// Adds a candidate (a lab's own); its id must be new.
void register_candidate(CandidatePtr candidate);

}  // namespace rheo::diagnose
