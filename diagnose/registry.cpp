#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "diagnose/described_candidate.hpp"

namespace rheo::diagnose {
namespace {

class DescribedCandidate final : public Candidate {
 public:
  explicit DescribedCandidate(CandidateDescription d) : d_(std::move(d)) {}
  std::string id() const override { return d_.id; }
  std::string catalogue_entry() const override { return d_.entry; }
  std::string signature() const override { return d_.signature; }
  std::string separating_measurement() const override { return d_.separating; }
  std::string separating_plan() const override { return d_.plan; }
  std::vector<Variant> variants(const VisitColumns& v) const override { return d_.variants(v); }
  std::optional<std::string> cannot_constrain(const VisitColumns& v) const override {
    return d_.cannot_constrain ? d_.cannot_constrain(v) : std::nullopt;
  }
  std::vector<std::string> look_alikes(const VisitColumns& v) const override {
    return d_.look_alikes ? d_.look_alikes(v) : std::vector<std::string>{};
  }
  void apply(const VisitColumns& v, const Baseline& b, std::size_t variant, std::span<const double> theta,
             Prediction& p) const override {
    d_.apply(v, b, variant, theta, p);
  }
  std::string describe(std::size_t variant, std::span<const double> theta,
                       std::span<const double> half_width) const override {
    return d_.describe(variant, theta, half_width);
  }

 private:
  CandidateDescription d_;
};

std::vector<CandidatePtr>& registry() {
  static std::vector<CandidatePtr> all = [] {
    std::vector<CandidatePtr> v;
    add_particle_candidates(v);
    add_bulk_candidates(v);
    add_instrument_candidates(v);
    return v;
  }();
  return all;
}

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

CandidatePtr make_candidate(CandidateDescription description) {
  return std::make_unique<DescribedCandidate>(std::move(description));
}

const std::vector<CandidatePtr>& candidates() {
  std::lock_guard lock(registry_mutex());
  return registry();
}

const Candidate* find_candidate(const std::string& id) {
  for (const auto& c : candidates())
    if (c->id() == id) return c.get();
  return nullptr;
}

void register_candidate(CandidatePtr candidate) {
  if (find_candidate(candidate->id()))
    throw std::invalid_argument(fmt::format("a candidate effect '{}' is registered already", candidate->id()));
  std::lock_guard lock(registry_mutex());
  registry().push_back(std::move(candidate));
}

bool one_normal_stress(const VisitColumns& v) { return relative_span(v.sigma_Pa) < 0.2; }
bool one_bed_height(const VisitColumns& v) { return relative_span(v.delta_mm) < 0.2; }

RateRange rate_range(const VisitColumns& v) {
  const auto [lo, hi] = std::minmax_element(v.gamma_dot_per_s.begin(), v.gamma_dot_per_s.end());
  return {*lo, *hi};
}

std::string with_error(double value, double half_width, const std::string& unit) {
  const double scale = std::max(std::abs(half_width), 1e-12);
  const int digits = std::clamp(1 - static_cast<int>(std::floor(std::log10(scale))), 0, 6);
  const std::string u = unit.empty() ? "" : " " + unit;
  if (!std::isfinite(half_width)) return fmt::format("{:.{}g}{} (interval unbounded)", value, 3, u);
  return fmt::format("{:.{}f} ± {:.{}f}{}", value, digits, half_width, digits, u);
}

}  // namespace rheo::diagnose
