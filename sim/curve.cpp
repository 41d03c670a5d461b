#include "sim/curve.hpp"

#include <chrono>

namespace rheo::sim {

Curve run_curve(const SimulationConfig& config, const std::vector<double>& rates, const ProgressSink& progress) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  ShearCell cell(config);
  Curve curve;
  curve.kappa = cell.kappa();
  curve.time_step_s = cell.time_step_s();
  curve.critical_time_step_s = cell.critical_time_step_s();
  curve.limiting_part = cell.limiting_part();
  curve.flow_particles = cell.flow_particles();
  curve.wall_particles = cell.wall_particles();
  curve.strip_length_mm = cell.strip_length_m() * 1e3;
  cell.settle();
  cell.compact();
  if (progress)
    progress("prepared: gap " + std::to_string(cell.gap_height_m() * 1e3) + " mm under " +
             std::to_string(cell.lid_stress_Pa()) + " Pa");
  const auto prepared = clock::now();
  curve.preparation_wall_s = std::chrono::duration<double>(prepared - start).count();
  for (const double rate : rates) curve.points.push_back(cell.shear(rate, progress));
  curve.shear_wall_s = std::chrono::duration<double>(clock::now() - prepared).count();
  curve.total_steps = cell.dem().steps();
  return curve;
}

nlohmann::json parameters_json(const SimulationConfig& c) {
  nlohmann::json j;
  j["material"] = {{"density", c.material.density_kg_m3},
                   {"shear-modulus-Pa", c.material.shear_modulus_Pa},
                   {"poisson", c.material.poisson},
                   {"mu", c.material.friction},
                   {"mu-rol", c.material.rolling_friction},
                   {"rolling-model", c.material.rolling_model},
                   {"rolling-damping", c.material.rolling_damping},
                   {"damping", c.material.local_damping},
                   {"restitution", c.material.restitution},
                   {"extra-parts", c.material.extra_parts}};
  // The moist-grain parameters (keys of [material]) only with extra parts, which are what reads
  // them: the JSON of a dry run stays as it was.
  if (!c.material.extra_parts.empty())
    j["material"].update(nlohmann::json{{"moisture-pct", c.material.moisture_pct},
                                        {"bound-water-pct", c.material.bound_water_pct},
                                        {"wet-contacts", c.material.wet_contacts},
                                        {"liquid-density", c.material.liquid_density_kg_m3},
                                        {"bridge-volume-fraction", c.material.bridge_volume_fraction},
                                        {"surface-tension", c.material.surface_tension_N_m},
                                        {"contact-angle-deg", c.material.contact_angle_deg},
                                        {"formation-time-s", c.material.formation_time_s},
                                        {"viscosity-Pa-s", c.material.viscosity_Pa_s},
                                        {"lubrication-min-gap-m", c.material.lubrication_min_gap_m},
                                        {"friction-mu-static", c.material.friction_mu_static},
                                        {"friction-v-c", c.material.friction_v_c_m_s},
                                        {"softening-temperature-K", c.material.softening_temperature_K},
                                        {"tg-solid-K", c.material.tg_solid_K},
                                        {"tg-water-K", c.material.tg_water_K},
                                        {"gordon-taylor-k", c.material.gordon_taylor_k},
                                        {"softening-width-K", c.material.softening_width_K},
                                        {"stiffness-ratio-rubbery", c.material.stiffness_ratio_rubbery},
                                        {"friction-ratio-rubbery", c.material.friction_ratio_rubbery}});
  j["cell"] = {{"particles", c.cell.particles},
               {"diameter-min-mm", c.cell.diameter_min_mm},
               {"diameter-max-mm", c.cell.diameter_max_mm},
               {"diameter-mean-mm", c.cell.diameter_mean_mm},
               {"diameter-sd-mm", c.cell.diameter_sd_mm},
               {"thickness-mm", c.cell.thickness_mm},
               {"strip-length-mm", c.cell.strip_length_mm},
               {"normal-stress-Pa", c.cell.normal_stress_Pa},
               {"min-layer-diameters", c.cell.min_layer_diameters},
               {"gravity", c.cell.gravity_m_s2},
               {"lid-mass-factor", c.cell.lid_mass_factor}};
  j["numerics"] = {{"stiffness-scale", c.numerics.stiffness_scale},
                   {"kappa-min", c.numerics.kappa_min},
                   {"force", c.numerics.force},
                   {"dt-fraction", c.numerics.time_step_fraction},
                   {"force-scale", c.numerics.force_scale},
                   {"skin-fraction", c.numerics.skin_fraction},
                   {"max-overlap-fraction", c.numerics.max_overlap_fraction},
                   {"seed", c.numerics.seed},
                   {"threads", c.numerics.threads}};
  j["protocol"] = {{"settle-time-s", c.protocol.settle_time_s},
                   {"settle-gravity-factor", c.protocol.settle_gravity_factor},
                   {"compaction-time-s", c.protocol.compaction_time_s},
                   {"transient-strain", c.protocol.transient_strain},
                   {"spin-up", c.protocol.spin_up},
                   {"balance-tolerance", c.protocol.balance_tolerance},
                   {"max-spin-up-strain", c.protocol.max_spin_up_strain},
                   {"sample-strain", c.protocol.sample_strain},
                   {"steady-count", c.protocol.steady_count},
                   {"steady-tolerance", c.protocol.steady_tolerance},
                   {"max-strain", c.protocol.max_strain},
                   {"profile-interval-strain", c.protocol.profile_interval_strain},
                   {"target-se", c.protocol.target_se},
                   {"se-bin-strain", c.protocol.se_bin_strain}};
  return j;
}

nlohmann::json point_json(const RatePoint& p) {
  nlohmann::json j = {{"gamma_dot_per_s", p.gamma_dot_per_s},
                      {"ratio", p.ratio},
                      {"ratio_se", p.ratio_se},
                      {"solid_fraction_se", p.solid_fraction_se},
                      {"independent_blocks", p.independent_blocks},
                      {"solid_fraction_blocks", p.solid_fraction_blocks},
                      {"ratio_block_strain", p.ratio_block_strain},
                      {"se_plateau", p.se_plateau},
                      {"ratio_se_block_strain", p.ratio_se_block_strain},
                      {"ratio_se_by_block", p.ratio_se_by_block},
                      {"sigma_Pa", p.sigma_Pa},
                      {"tau_Pa", p.tau_Pa},
                      {"solid_fraction", p.solid_fraction},
                      {"inertial_number", p.inertial_number},
                      {"band_width_mm", p.band_width_mm},
                      {"steps", p.steps},
                      {"bulk_shear_rate_per_s", p.bulk_shear_rate_per_s},
                      {"bottom_tau_Pa", p.bottom_tau_Pa},
                      {"bottom_sigma_Pa", p.bottom_sigma_Pa},
                      {"wall_shear_imbalance", p.wall_shear_imbalance},
                      {"wall_shear_imbalance_se", p.wall_shear_imbalance_se},
                      {"momentum_balanced", p.momentum_balanced},
                      {"transient_steps", p.transient_steps},
                      {"transient_strain", p.transient_strain},
                      {"coordination", p.coordination},
                      {"gap_height_mm", p.gap_height_mm},
                      {"wall_velocity_m_s", p.wall_velocity_m_s},
                      {"strain", p.strain},
                      {"steady", p.steady},
                      {"profile_height_mm", p.profile_height_mm},
                      {"profile_velocity_m_s", p.profile_velocity_m_s}};
  // Only when a target was asked for, so that a run without one records what it always did.
  if (p.target_se > 0) {
    j["target_se"] = p.target_se;
    j["target_se_met"] = p.target_se_met;
  }
  return j;
}

nlohmann::json curve_json(const SimulationConfig& config, const Curve& curve) {
  nlohmann::json j;
  j["kind"] = "dem-shear-cell-2d";
  j["parameters"] = parameters_json(config);
  j["seed"] = config.numerics.seed;
  j["kappa"] = curve.kappa;
  j["time_step_s"] = curve.time_step_s;
  j["critical_time_step_s"] = curve.critical_time_step_s;
  j["time_step_limited_by"] = curve.limiting_part;
  j["flow_particles"] = curve.flow_particles;
  j["wall_particles"] = curve.wall_particles;
  j["strip_length_mm"] = curve.strip_length_mm;
  j["preparation_wall_s"] = curve.preparation_wall_s;
  j["shear_wall_s"] = curve.shear_wall_s;
  j["total_steps"] = curve.total_steps;
  j["points"] = nlohmann::json::array();
  for (const auto& p : curve.points) j["points"].push_back(point_json(p));
  return j;
}

}  // namespace rheo::sim
