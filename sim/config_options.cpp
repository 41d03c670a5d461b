#include "sim/config_options.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.hpp"

namespace rheo::sim {

const std::vector<NumberOption>& number_options() {
  using C = SimulationConfig;
  static const std::vector<NumberOption> options = {
      {"--mu", "sliding friction coefficient", [](C& c) { return &c.material.friction; }},
      {"--mu-rol", "rolling friction coefficient (Eq. 16 or Ai et al.)",
       [](C& c) { return &c.material.rolling_friction; }},
      {"--rolling-damping", "eta_r of the Ai type C rolling dashpot", [](C& c) { return &c.material.rolling_damping; }},
      {"--damping", "PFC local damping C (Eq. 18), 0 = off", [](C& c) { return &c.material.local_damping; }},
      {"--restitution", "normal restitution coefficient e (viscous damping, LAMMPS tsuji); 1 = off",
       [](C& c) { return &c.material.restitution; }},
      {"--shear-modulus-Pa", "grain shear modulus G", [](C& c) { return &c.material.shear_modulus_Pa; }},
      {"--poisson", "grain Poisson ratio", [](C& c) { return &c.material.poisson; }},
      {"--density", "grain density, kg/m3", [](C& c) { return &c.material.density_kg_m3; }},
      {"--normal-stress-Pa", "servo target on the lid", [](C& c) { return &c.cell.normal_stress_Pa; }},
      {"--diameter-min-mm", "smallest grain diameter", [](C& c) { return &c.cell.diameter_min_mm; }},
      {"--diameter-max-mm", "largest grain diameter", [](C& c) { return &c.cell.diameter_max_mm; }},
      {"--diameter-mean-mm", "mean grain diameter", [](C& c) { return &c.cell.diameter_mean_mm; }},
      {"--diameter-sd-mm", "standard deviation of the grain diameter", [](C& c) { return &c.cell.diameter_sd_mm; }},
      {"--thickness-mm", "out-of-plane thickness of the disks (mass and stress)",
       [](C& c) { return &c.cell.thickness_mm; }},
      {"--strip-length-mm", "length of the periodic strip (default: pi d / 10 of the profile)",
       [](C& c) { return &c.cell.strip_length_mm; }},
      {"--min-layer-diameters", "least settled layer thickness, in mean diameters",
       [](C& c) { return &c.cell.min_layer_diameters; }},
      {"--lid-mass-factor", "lid mass / bed mass", [](C& c) { return &c.cell.lid_mass_factor; }},
      {"--stiffness-scale", "G used = G * scale, for speed (kappa is reported)",
       [](C& c) { return &c.numerics.stiffness_scale; }},
      {"--kappa-min", "rigid limit of kappa", [](C& c) { return &c.numerics.kappa_min; }},
      {"--dt-fraction", "time step / critical time step", [](C& c) { return &c.numerics.time_step_fraction; }},
      {"--max-overlap-fraction", "blow-up guard: an overlap beyond this fraction of the smaller radius stops the run",
       [](C& c) { return &c.numerics.max_overlap_fraction; }},
      {"--transient-strain", "strain dropped after each rate change",
       [](C& c) { return &c.protocol.transient_strain; }},
      {"--sample-strain", "strain between values of the steady criterion",
       [](C& c) { return &c.protocol.sample_strain; }},
      {"--steady-tolerance", "steady when the last values agree within this fraction",
       [](C& c) { return &c.protocol.steady_tolerance; }},
      {"--max-strain", "give up on steadiness after this strain", [](C& c) { return &c.protocol.max_strain; }},
      {"--balance-tolerance", "a record whose walls' shear stresses differ by more than this fraction is spin-up",
       [](C& c) { return &c.protocol.balance_tolerance; }},
      {"--max-spin-up-strain", "strain that may be dropped as spin-up at one rate beyond the transient (0 = none)",
       [](C& c) { return &c.protocol.max_spin_up_strain; }},
      {"--settle-time-s", "gravity settling time", [](C& c) { return &c.protocol.settle_time_s; }},
      {"--compaction-time-s", "compaction time under the lid", [](C& c) { return &c.protocol.compaction_time_s; }},
      // Moist grains: read by the parts named in --extra-parts (docs/dem.md, sim/moist_parts.hpp).
      {"--moisture-pct", "grain moisture, wet basis % w/w (bridge volume, softening)",
       [](C& c) { return &c.material.moisture_pct; }},
      {"--bound-water-pct", "bound water not in bridges, g per 100 g dry solid",
       [](C& c) { return &c.material.bound_water_pct; }},
      {"--wet-contacts", "bridges sharing a grain's free water Z_w", [](C& c) { return &c.material.wet_contacts; }},
      {"--liquid-density", "bridge liquid density, kg/m3", [](C& c) { return &c.material.liquid_density_kg_m3; }},
      {"--bridge-volume-fraction", "bridge volume / volume of the sphere of radius 2R* (0 = from the moisture)",
       [](C& c) { return &c.material.bridge_volume_fraction; }},
      {"--surface-tension", "surface tension of the bridge liquid, N/m",
       [](C& c) { return &c.material.surface_tension_N_m; }},
      {"--contact-angle-deg", "contact angle of the bridge liquid, degrees",
       [](C& c) { return &c.material.contact_angle_deg; }},
      {"--formation-time-s", "bridge formation time tau_f (0 = instant)",
       [](C& c) { return &c.material.formation_time_s; }},
      {"--viscosity-Pa-s", "viscosity of the bridge liquid (bridge_viscous)",
       [](C& c) { return &c.material.viscosity_Pa_s; }},
      {"--lubrication-min-gap-m", "roughness cut-off h_min of the lubrication force, m",
       [](C& c) { return &c.material.lubrication_min_gap_m; }},
      {"--friction-mu-static", "mu_s of friction_rate (--mu is mu_d)",
       [](C& c) { return &c.material.friction_mu_static; }},
      {"--friction-v-c", "slip speed v_c of friction_rate, m/s", [](C& c) { return &c.material.friction_v_c_m_s; }},
      {"--softening-temperature-K", "grain temperature T (softening)",
       [](C& c) { return &c.material.softening_temperature_K; }},
      {"--tg-solid-K", "Gordon-Taylor Tg of the dry solid, K", [](C& c) { return &c.material.tg_solid_K; }},
      {"--tg-water-K", "Gordon-Taylor Tg of water, K", [](C& c) { return &c.material.tg_water_K; }},
      {"--gordon-taylor-k", "Gordon-Taylor constant k", [](C& c) { return &c.material.gordon_taylor_k; }},
      {"--softening-width-K", "width a_T of the Fermi drop, K", [](C& c) { return &c.material.softening_width_K; }},
      {"--stiffness-ratio-rubbery", "stiffness far above Tg / the material's (glassy) stiffness",
       [](C& c) { return &c.material.stiffness_ratio_rubbery; }},
      {"--friction-ratio-rubbery", "friction far above Tg / the material's friction",
       [](C& c) { return &c.material.friction_ratio_rubbery; }},
  };
  return options;
}

const NumberOption* find_number_option(std::string_view name) {
  const auto& options = number_options();
  const auto it = std::find_if(options.begin(), options.end(), [&](const NumberOption& o) { return o.name == name; });
  return it == options.end() ? nullptr : &*it;
}

void apply_overrides(const ConfigOverrides& o, SimulationConfig& config, const std::string& source,
                     const std::string& field_prefix) {
  for (const auto& [name, value] : o.numbers) {
    const auto* option = find_number_option(name);
    if (option == nullptr) throw InputError({source, 0, name}, "unknown numeric option");
    *option->field(config) = value;
  }
  if (o.particles) config.cell.particles = *o.particles;
  if (o.threads) config.numerics.threads = *o.threads;
  if (o.seed) config.numerics.seed = *o.seed;
  if (o.steady_count) config.protocol.steady_count = *o.steady_count;
  if (o.rolling_model) config.material.rolling_model = *o.rolling_model;
  if (o.spin_up) config.protocol.spin_up = *o.spin_up;
  if (o.simd) {
    const auto simd = parse_simd(*o.simd);
    if (!simd)
      throw InputError({source, 0, field_prefix + "simd"},
                       "expected auto, baseline, avx2 or avx512, got '" + *o.simd + "'");
    if (!simd_supported(*simd))
      throw InputError({source, 0, field_prefix + "simd"}, "this CPU cannot run the contact kernel with " + *o.simd +
                                                               "; expected auto, baseline or a level it has");
    config.numerics.simd = *simd;
  }
  if (o.extra_parts) config.material.extra_parts = *o.extra_parts;
  if (o.force) config.numerics.force = true;
  if (o.kappa) {
    if (!(*o.kappa > 0)) throw InputError({source, 0, field_prefix + "kappa"}, "expected a positive stiffness number");
    config.numerics.stiffness_scale =
        std::min(1.0, stiffness_scale_for_kappa(config.material, *o.kappa, config.cell.normal_stress_Pa));
  }
  if (o.target_se) {
    // Asked for by name it asks for a target: 0 (off, as in a material file) is refused here.
    if (!(*o.target_se > 0 && *o.target_se < 1))
      throw InputError({source, 0, field_prefix + "target-se"},
                       fmt::format("expected a relative standard error of tau/sigma in (0, 1), e.g. 0.01 for 1 %, "
                                   "got {}",
                                   *o.target_se));
    config.protocol.target_se = *o.target_se;
  }
}

}  // namespace rheo::sim
