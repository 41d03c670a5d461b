#pragma once
// The diagnosis drawn: measured τ/σ against the calibrated simulation and the extended model, and
// the residuals along the axis where the mismatch sits, before and after.
#include "diagnose/diagnosis.hpp"
#include "report/gnuplot.hpp"

namespace rheo::report {

// The DEM confirmation's curves (calibrated, per visit): the DEM without and with the part.
struct DemOverlay {
  std::string part;
  std::vector<double> before, after;
};

Figure diagnosis_figure(const diagnose::Diagnosis& d, const std::vector<std::string>& log_names,
                        const DemOverlay* dem = nullptr);

}  // namespace rheo::report
