#pragma once
// Locating the mismatch: the calibrated baseline's residuals, normalised by their uncertainty,
// tested for structure along every axis the data have (rate, speed, normal stress, bed height,
// moisture, time, strain, leg, repetition, each extra channel), and the range on the most telling
// axis where the residual sits.
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"
#include "diagnose/fit.hpp"

namespace rheo::diagnose {

struct AxisTest {
  std::string axis;   // column name, e.g. "gamma_dot_per_s"
  std::string label;  // "γ̇", for text
  std::string unit;
  std::size_t bins = 0;
  double chi2 = 0;  // of the bin means about zero, against the visits' own scatter
  double p_value = 1;
  double from = 0, to = 0, size = 0;  // the run of bins where the residual sits
};

struct Location {
  std::vector<AxisTest> axes;        // every axis tested, most significant first
  std::optional<Mismatch> mismatch;  // empty when no axis shows structure (Bonferroni over axes, 1 %)
};

Location locate(const VisitColumns& v, const ModelFit& baseline, const std::vector<char>& use);

}  // namespace rheo::diagnose
