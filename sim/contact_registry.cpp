#include "sim/contact_registry.hpp"

#include <algorithm>
#include <map>
#include <mutex>

#include "core/error.hpp"
#include "sim/contact_parts.hpp"
#include "sim/moist_parts.hpp"

namespace rheo::sim {
namespace {

ElasticPair pair_of(const Material& m) { return elastic_pair(m.shear_modulus_Pa, m.poisson); }

std::map<std::string, ContactPartFactory>& registry() {
  static std::map<std::string, ContactPartFactory> parts = {
      {"hertz", [](const Material& m) { return std::make_unique<HertzNormal>(pair_of(m)); }},
      {"tsuji", [](const Material& m) { return std::make_unique<TsujiDamping>(pair_of(m), m.restitution); }},
      {"mindlin", [](const Material& m) { return std::make_unique<MindlinTangential>(pair_of(m)); }},
      {"coulomb", [](const Material& m) { return std::make_unique<CoulombFriction>(m.friction); }},
      {"rolling_a", [](const Material& m) { return std::make_unique<RollingConstantTorque>(m.rolling_friction); }},
      {"rolling_c",
       [](const Material& m) {
         return std::make_unique<RollingElasticPlastic>(m.rolling_friction, m.rolling_damping);
       }},
      {"rolling_eq16",
       [](const Material& m) { return std::make_unique<RollingSlipEq16>(pair_of(m), m.rolling_friction); }},
      // Moist grains (sim/moist_parts.hpp), only built when extra-parts names them.
      {"capillary_willett",
       [](const Material& m) {
         return std::make_unique<CapillaryWillett>(bridge_liquid(m), m.surface_tension_N_m, m.formation_time_s);
       }},
      {"bridge_viscous",
       [](const Material& m) {
         return std::make_unique<BridgeViscous>(bridge_liquid(m), m.viscosity_Pa_s, m.lubrication_min_gap_m);
       }},
      {"friction_rate",
       [](const Material& m) {
         return std::make_unique<RateFriction>(m.friction, m.friction_mu_static, m.friction_v_c_m_s);
       }},
      {"softening", [](const Material& m) { return std::make_unique<MoistureSoftening>(m); }},
  };
  return parts;
}

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

void register_contact_part(const std::string& name, ContactPartFactory factory) {
  std::lock_guard lock(registry_mutex());
  registry()[name] = std::move(factory);
}

std::vector<std::string> registered_contact_parts() {
  std::lock_guard lock(registry_mutex());
  std::vector<std::string> names;
  for (const auto& [name, factory] : registry()) names.push_back(name);
  return names;
}

ContactPartPtr make_contact_part(const std::string& name, const Material& scaled_material) {
  ContactPartFactory factory;
  {
    std::lock_guard lock(registry_mutex());
    const auto it = registry().find(name);
    if (it != registry().end()) factory = it->second;
  }
  if (!factory) {
    std::string known;
    for (const auto& n : registered_contact_parts()) known += (known.empty() ? "" : ", ") + n;
    throw InputError(InputLocation{"", 0, "contact part"},
                     "unknown contact part '" + name + "'; known parts: " + known);
  }
  return factory(scaled_material);
}

Material adjusted_material(const Material& original) {
  Material m = original;
  for (const auto& name : original.extra_parts) {
    const auto part = make_contact_part(name, original);
    if (part->stage() == ContactStage::material) part->adjust_material(m);
  }
  return m;
}

ContactLaw build_contact_law(const Material& original) {
  ContactLaw law;
  // Parts of stage `material` (softening) change the constants the others are made from.
  const Material m = adjusted_material(original);
  std::vector<ContactPartPtr> extras;
  std::vector<std::string> replaced;
  for (const auto& name : m.extra_parts) {
    extras.push_back(make_contact_part(name, m));
    if (!extras.back()->replaces().empty()) replaced.push_back(extras.back()->replaces());
  }
  auto wanted = [&](const std::string& name) {
    return std::find(replaced.begin(), replaced.end(), name) == replaced.end();
  };
  law.add(make_contact_part("hertz", m));
  if (m.restitution < 1) law.add(make_contact_part("tsuji", m));
  law.add(make_contact_part("mindlin", m));
  if (wanted("coulomb")) law.add(make_contact_part("coulomb", m));
  if (m.rolling_friction > 0) {
    if (m.rolling_model == "eq16") law.add(make_contact_part("rolling_eq16", m));
    if (m.rolling_model == "ai_a") law.add(make_contact_part("rolling_a", m));
    if (m.rolling_model == "ai_c") {
      auto part = make_contact_part("rolling_c", m);
      static_cast<RollingElasticPlastic*>(part.get())
          ->set_normal_law(static_cast<const HertzNormal*>(law.find("hertz")));
      law.add(std::move(part));
    }
  }
  for (auto& part : extras) law.add(std::move(part));
  return law;
}

}  // namespace rheo::sim
