#include "sim/material_file.hpp"

#include <toml++/toml.h>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "core/error.hpp"

namespace rheo::sim {
namespace {

using Setter = std::function<void(const toml::node&, const std::string& key)>;

struct Binder {
  std::string source;

  [[noreturn]] void fail(const toml::node& node, const std::string& key, const std::string& what) const {
    throw InputError(InputLocation{source, node.source().begin.line, key}, what);
  }
  Setter number(double& target) const {
    return [this, &target](const toml::node& node, const std::string& key) {
      const auto v = node.value<double>();
      if (!v || node.is_boolean()) fail(node, key, "expected a number");
      target = *v;
    };
  }
  Setter integer(int& target) const {
    return [this, &target](const toml::node& node, const std::string& key) {
      const auto v = node.as_integer();
      if (v == nullptr) fail(node, key, "expected an integer");
      target = static_cast<int>(v->get());
    };
  }
  Setter seed(std::uint64_t& target) const {
    return [this, &target](const toml::node& node, const std::string& key) {
      const auto v = node.as_integer();
      if (v == nullptr || v->get() < 0) fail(node, key, "expected a non-negative integer seed");
      target = static_cast<std::uint64_t>(v->get());
    };
  }
  Setter text(std::string& target) const {
    return [this, &target](const toml::node& node, const std::string& key) {
      const auto v = node.value<std::string>();
      if (!v) fail(node, key, "expected a string");
      target = *v;
    };
  }
  Setter flag(bool& target) const {
    return [this, &target](const toml::node& node, const std::string& key) {
      const auto v = node.value<bool>();
      if (!v) fail(node, key, "expected true or false");
      target = *v;
    };
  }
  Setter names(std::vector<std::string>& target) const {
    return [this, &target](const toml::node& node, const std::string& key) {
      const auto* array = node.as_array();
      if (array == nullptr) fail(node, key, "expected an array of part names");
      target.clear();
      for (const auto& item : *array) {
        const auto v = item.value<std::string>();
        if (!v) fail(item, key, "expected a part name (string)");
        target.push_back(*v);
      }
    };
  }
};

}  // namespace

void apply_material_text(const std::string& toml_text, const std::string& source_name, SimulationConfig& c) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(InputLocation{source_name, e.source().begin.line, ""},
                     std::string("not valid TOML: ") + std::string(e.description()));
  }
  const Binder b{source_name};
  std::map<std::string, std::map<std::string, Setter>> tables;
  auto& m = tables["material"];
  m["density"] = b.number(c.material.density_kg_m3);
  m["shear-modulus-Pa"] = b.number(c.material.shear_modulus_Pa);
  m["poisson"] = b.number(c.material.poisson);
  m["mu"] = b.number(c.material.friction);
  m["mu-rol"] = b.number(c.material.rolling_friction);
  m["rolling-model"] = b.text(c.material.rolling_model);
  m["rolling-damping"] = b.number(c.material.rolling_damping);
  m["damping"] = b.number(c.material.local_damping);
  m["restitution"] = b.number(c.material.restitution);
  m["extra-parts"] = b.names(c.material.extra_parts);
  m["moisture-pct"] = b.number(c.material.moisture_pct);
  m["bound-water-pct"] = b.number(c.material.bound_water_pct);
  m["wet-contacts"] = b.number(c.material.wet_contacts);
  m["liquid-density"] = b.number(c.material.liquid_density_kg_m3);
  m["bridge-volume-fraction"] = b.number(c.material.bridge_volume_fraction);
  m["surface-tension"] = b.number(c.material.surface_tension_N_m);
  m["contact-angle-deg"] = b.number(c.material.contact_angle_deg);
  m["formation-time-s"] = b.number(c.material.formation_time_s);
  m["viscosity-Pa-s"] = b.number(c.material.viscosity_Pa_s);
  m["lubrication-min-gap-m"] = b.number(c.material.lubrication_min_gap_m);
  m["friction-mu-static"] = b.number(c.material.friction_mu_static);
  m["friction-v-c"] = b.number(c.material.friction_v_c_m_s);
  m["softening-temperature-K"] = b.number(c.material.softening_temperature_K);
  m["tg-solid-K"] = b.number(c.material.tg_solid_K);
  m["tg-water-K"] = b.number(c.material.tg_water_K);
  m["gordon-taylor-k"] = b.number(c.material.gordon_taylor_k);
  m["softening-width-K"] = b.number(c.material.softening_width_K);
  m["stiffness-ratio-rubbery"] = b.number(c.material.stiffness_ratio_rubbery);
  m["friction-ratio-rubbery"] = b.number(c.material.friction_ratio_rubbery);
  auto& cell = tables["cell"];
  cell["particles"] = b.integer(c.cell.particles);
  cell["diameter-min-mm"] = b.number(c.cell.diameter_min_mm);
  cell["diameter-max-mm"] = b.number(c.cell.diameter_max_mm);
  cell["diameter-mean-mm"] = b.number(c.cell.diameter_mean_mm);
  cell["diameter-sd-mm"] = b.number(c.cell.diameter_sd_mm);
  cell["thickness-mm"] = b.number(c.cell.thickness_mm);
  cell["strip-length-mm"] = b.number(c.cell.strip_length_mm);
  cell["normal-stress-Pa"] = b.number(c.cell.normal_stress_Pa);
  cell["min-layer-diameters"] = b.number(c.cell.min_layer_diameters);
  cell["gravity"] = b.number(c.cell.gravity_m_s2);
  cell["lid-mass-factor"] = b.number(c.cell.lid_mass_factor);
  auto& n = tables["numerics"];
  n["stiffness-scale"] = b.number(c.numerics.stiffness_scale);
  n["kappa-min"] = b.number(c.numerics.kappa_min);
  n["force"] = b.flag(c.numerics.force);
  n["dt-fraction"] = b.number(c.numerics.time_step_fraction);
  n["force-scale"] = b.number(c.numerics.force_scale);
  n["skin-fraction"] = b.number(c.numerics.skin_fraction);
  n["max-overlap-fraction"] = b.number(c.numerics.max_overlap_fraction);
  n["seed"] = b.seed(c.numerics.seed);
  n["threads"] = b.integer(c.numerics.threads);
  auto& p = tables["protocol"];
  p["settle-time-s"] = b.number(c.protocol.settle_time_s);
  p["settle-gravity-factor"] = b.number(c.protocol.settle_gravity_factor);
  p["compaction-time-s"] = b.number(c.protocol.compaction_time_s);
  p["transient-strain"] = b.number(c.protocol.transient_strain);
  p["spin-up"] = b.text(c.protocol.spin_up);
  p["balance-tolerance"] = b.number(c.protocol.balance_tolerance);
  p["max-spin-up-strain"] = b.number(c.protocol.max_spin_up_strain);
  p["sample-strain"] = b.number(c.protocol.sample_strain);
  p["steady-count"] = b.integer(c.protocol.steady_count);
  p["steady-tolerance"] = b.number(c.protocol.steady_tolerance);
  p["max-strain"] = b.number(c.protocol.max_strain);
  p["profile-interval-strain"] = b.number(c.protocol.profile_interval_strain);
  p["target-se"] = b.number(c.protocol.target_se);
  p["se-bin-strain"] = b.number(c.protocol.se_bin_strain);

  for (const auto& [table_key, node] : root) {
    const std::string table_name(table_key.str());
    if (table_name == "name" || table_name == "reference") continue;
    const auto t = tables.find(table_name);
    if (t == tables.end() || !node.is_table())
      b.fail(node, table_name, "unknown table; expected [material], [cell], [numerics] or [protocol]");
    for (const auto& [key, value] : *node.as_table()) {
      const std::string name(key.str());
      const auto setter = t->second.find(name);
      if (setter == t->second.end()) b.fail(value, table_name + "." + name, "unknown key in [" + table_name + "]");
      setter->second(value, table_name + "." + name);
    }
  }
}

void apply_material_file(const std::string& path, SimulationConfig& config) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(InputLocation{path, 0, ""}, "cannot open the material file");
  std::ostringstream text;
  text << in.rdbuf();
  apply_material_text(text.str(), path, config);
}

}  // namespace rheo::sim
