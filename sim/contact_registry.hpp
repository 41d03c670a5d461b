#pragma once
// Contact parts by name, like LAMMPS styles: a material file or an extension asks for "hertz",
// "tsuji", "mindlin", "coulomb", "rolling_a", "rolling_c", "rolling_eq16", or any part
// registered later with register_contact_part().
#include <functional>
#include <string>
#include <vector>

#include "sim/contact_law.hpp"
#include "sim/material.hpp"

namespace rheo::sim {

// What a factory may read: the material (already stiffness-scaled) and its elastic pair.
using ContactPartFactory = std::function<ContactPartPtr(const Material& scaled_material)>;

void register_contact_part(const std::string& name, ContactPartFactory factory);
std::vector<std::string> registered_contact_parts();
// Throws InputError naming the unknown part and the known ones.
ContactPartPtr make_contact_part(const std::string& name, const Material& scaled_material);

// The material as the parts see it: after the parts of stage `material` (softening) named in its
// extra_parts have changed it, in their order.
Material adjusted_material(const Material& scaled_material);

// The law of a material: hertz, tsuji (if e < 1), mindlin, coulomb, the rolling model, and the
// extra parts (a part that replaces() a built-in one, as friction_rate does coulomb, stands in for
// it). `scaled_material` carries G already multiplied by the stiffness scale.
ContactLaw build_contact_law(const Material& scaled_material);

}  // namespace rheo::sim
