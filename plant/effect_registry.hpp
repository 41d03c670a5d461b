#pragma once
// The concealed effects the simulated rig knows, by id. Each is one file in plant/effects/ that
// defines `EffectType <id>_effect()`; plant/effects/effects.def lists them, so adding an effect is
// that file and one line.
#include <string>
#include <vector>

#include "plant/effect.hpp"

namespace rheo::plant {

// Every effect type, in catalogue order.
const std::vector<EffectType>& effect_types();
// Throws InputError naming `option`, the id and the known ids.
const EffectType& effect_type(const std::string& id, const std::string& option = "--effect");

// Parses "ID" or "ID:name=value,name=value" into a spec with every parameter (defaults filled
// in). Throws InputError naming `option`, the id and, for a bad parameter, its name, what was
// given and the range.
EffectSpec parse_effect_spec(const std::string& text, const std::string& option = "--effect");

EffectPtr make_effect(const EffectSpec& spec);

// The list `rheo dryrun --list-effects` prints: each effect, its mechanism, its parameters with
// unit, range and default.
std::string describe_effects();

}  // namespace rheo::plant
