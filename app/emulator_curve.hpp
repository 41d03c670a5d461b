#pragma once
// A simulated curve made by the DEM emulator instead of the DEM: τ/σ and φ at given parameters,
// at one normal stress over a range of rates, in the form `rheo diagnose` takes `--simulated`
// curves (its baseline). The emulator's predictive SD is the points' ratio_se.
#include <map>
#include <string>

#include "diagnose/diagnosis.hpp"
#include "emulator/emulator.hpp"

namespace rheo::app {

struct EmulatorCurveRequest {
  std::map<std::string, double> parameters;  // mu, mu-rol, damping (those the emulator has free)
  double sigma_Pa = 0;
  double rate_low_per_s = 0, rate_high_per_s = 0;
  int rates = 12;
};

diagnose::SimulatedCurve emulator_curve(const emulator::Emulator& e, const EmulatorCurveRequest& request,
                                        const std::string& source);

// The parameters a diagnosis uses: the values of `rheo calibrate --json` (parameters and held),
// or a material file's μ, μ_rol and C.
std::map<std::string, double> parameters_from_calibration(const std::string& path);
std::map<std::string, double> parameters_from_material(const std::string& path);

}  // namespace rheo::app
