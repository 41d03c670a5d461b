#pragma once
// Reading a simulation's parameters from a TOML material file: tables [material], [cell],
// [numerics], [protocol] whose keys are the command-line option names (sim/materials/*.toml).
// Unknown keys and wrong types are errors naming the file, the key and what was expected.
#include <string>

#include "sim/material.hpp"

namespace rheo::sim {

// Overwrites the fields the file sets; leaves the others as they are.
void apply_material_file(const std::string& path, SimulationConfig& config);
void apply_material_text(const std::string& toml_text, const std::string& source_name, SimulationConfig& config);

}  // namespace rheo::sim
