#pragma once
// The named settings of a simulation that can be given on the command line of `rheo simulate`
// and in the [numerics] table of a sweep's design file (sweep/design.hpp): one list of names, one
// way of applying them, so that a sweep run and a `rheo simulate` run with the same settings are
// the same run. Names are the command-line option names ("--mu"); a material file's keys are the
// same names without "--" (sim/material_file.hpp).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/material.hpp"

namespace rheo::sim {

struct NumberOption {
  const char* name;  // "--mu"
  const char* help;
  double* (*field)(SimulationConfig&);
};

// Every numeric parameter that can be given by name as well as in a material file.
const std::vector<NumberOption>& number_options();
// The option called `name` ("--mu"), or nullptr.
const NumberOption* find_number_option(std::string_view name);

// Settings given by name on top of a material file; unset ones leave the file's values.
struct ConfigOverrides {
  std::map<std::string, double> numbers;  // by option name, "--mu"
  std::optional<int> particles, threads, steady_count;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> rolling_model;
  std::optional<std::string> spin_up;
  std::optional<std::string> simd;  // "auto", "baseline", "avx2", "avx512"
  std::optional<std::vector<std::string>> extra_parts;
  bool force = false;
  std::optional<double> kappa;      // choose the stiffness scale that gives this kappa
  std::optional<double> target_se;  // relative SE of tau/sigma each rate continues to
};

// Applies the overrides in the order `rheo simulate` always has: the numbers, the integers and
// names, then kappa (it depends on the material and sigma_n, so it comes after them), then the
// SE target. Errors name `source` and the option as `field_prefix` + name ("--kappa" on the
// command line, "numerics.kappa" in a design file). Does not validate the whole config.
void apply_overrides(const ConfigOverrides& overrides, SimulationConfig& config, const std::string& source,
                     const std::string& field_prefix = "--");

}  // namespace rheo::sim
