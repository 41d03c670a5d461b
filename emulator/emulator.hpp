#pragma once
// The DEM's τ/σ and solid fraction φ as smooth functions of the free material parameters (those
// that vary over the training runs: μ, μ_rol, local damping C, and σ_n when it varies) and log10 I
// (nominal: the wall speed over the gap, the servo's σ_n):
// one Gaussian process each (emulator/gaussian_process.hpp), read from and written to JSON with
// the provenance of its training store.
#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "emulator/gaussian_process.hpp"

namespace rheo::emulator {

// One training point: the inputs by name (parameters and "log10_I"), the outputs and their SEs.
struct TrainingPoint {
  std::map<std::string, double> inputs;
  double ratio = 0, ratio_se = 0;
  double solid_fraction = 0, solid_fraction_se = 0;
  std::int64_t run = 0;  // store id of the DEM run
  std::uint64_t seed = 0;
};

struct InputRange {
  std::string name;  // "mu", "mu-rol", "damping", "normal-stress-Pa", "log10_I"
  double low = 0, high = 1;
  double scale(double v) const { return high > low ? (v - low) / (high - low) : 0.0; }
};

// Names of the material parameters the emulator may treat as free, as `rheo simulate` spells them.
const std::vector<std::string>& candidate_parameters();
inline constexpr const char* log_inertial_number = "log10_I";

struct EmulatorPrediction {
  Prediction ratio, solid_fraction;
};

class Emulator {
 public:
  Emulator() = default;
  // Trains both processes. `free` names the varying parameters (in this order), `fixed` the values of
  // the candidates that did not vary.
  static Emulator train(const std::vector<TrainingPoint>& points, const std::vector<std::string>& free,
                        const std::map<std::string, double>& fixed, const FitOptions& options);

  // Inputs in the order of inputs(); raw (unscaled) values.
  EmulatorPrediction predict(const std::vector<double>& raw) const;
  double predict_ratio_mean(const double* raw) const;
  Prediction predict_ratio(const double* raw) const;
  Prediction predict_solid_fraction(const double* raw) const;

  const std::vector<InputRange>& inputs() const { return inputs_; }
  std::optional<std::size_t> input_index(const std::string& name) const;
  const std::vector<std::string>& free_parameters() const { return free_; }
  const std::map<std::string, double>& fixed_parameters() const { return fixed_; }
  const GaussianProcess& ratio_process() const { return ratio_; }
  const GaussianProcess& solid_fraction_process() const { return solid_fraction_; }
  const std::vector<TrainingPoint>& training() const { return training_; }
  std::vector<double> raw_inputs(const TrainingPoint& p) const;

  // Grain constants for I = γ̇ d √(ρ/σ) (GDR MiDi 2004), from the training runs.
  double particle_d_mm = 0, particle_density_kg_m3 = 0;
  double normal_stress_Pa = 0;  // the training runs' σ_n when it did not vary
  nlohmann::json provenance;    // db_sha256, rows, software_version, design, command

  nlohmann::json to_json() const;
  // `source` names the file in errors.
  static Emulator from_json(const nlohmann::json& j, const std::string& source);

 private:
  void scale(const double* raw, double* scaled) const;
  std::vector<InputRange> inputs_;
  std::vector<std::string> free_;
  std::map<std::string, double> fixed_;
  std::vector<TrainingPoint> training_;
  GaussianProcess ratio_, solid_fraction_;
};

}  // namespace rheo::emulator
