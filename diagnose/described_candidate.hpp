#pragma once
// A candidate written as data: its texts and three functions. Most effects are a line or two of
// physics, and this keeps each one to its law instead of a class of boilerplate.
#include <functional>

#include "diagnose/candidate.hpp"

namespace rheo::diagnose {

struct CandidateDescription {
  std::string id, entry, signature, separating, plan;
  std::function<std::vector<Variant>(const VisitColumns&)> variants;
  std::function<std::optional<std::string>(const VisitColumns&)> cannot_constrain;
  std::function<std::vector<std::string>(const VisitColumns&)> look_alikes;
  std::function<void(const VisitColumns&, const Baseline&, std::size_t, std::span<const double>, Prediction&)> apply;
  std::function<std::string(std::size_t, std::span<const double>, std::span<const double>)> describe;
};

CandidatePtr make_candidate(CandidateDescription description);

// The rate range of the visits, for parameter ranges that must stay near the data.
struct RateRange {
  double low_per_s, high_per_s;
};
RateRange rate_range(const VisitColumns& v);

// Whether the design varies the normal stress, the bed height (by more than 20 %).
bool one_normal_stress(const VisitColumns& v);
bool one_bed_height(const VisitColumns& v);

// "430 ± 60 Pa" with a sensible number of digits.
std::string with_error(double value, double half_width, const std::string& unit);

// The groups of candidates, one file each by catalogue section.
void add_particle_candidates(std::vector<CandidatePtr>& to);    // A1-A5
void add_bulk_candidates(std::vector<CandidatePtr>& to);        // B6-B10
void add_instrument_candidates(std::vector<CandidatePtr>& to);  // C11-C18

}  // namespace rheo::diagnose
