#pragma once
// The diagnosis drawn: measured τ/σ against the calibrated simulation and the extended model, and
// the residuals along the axis where the mismatch sits, before and after.
#include "diagnose/diagnosis.hpp"
#include "report/gnuplot.hpp"

namespace rheo::report {

Figure diagnosis_figure(const diagnose::Diagnosis& d, const std::vector<std::string>& log_names);

}  // namespace rheo::report
