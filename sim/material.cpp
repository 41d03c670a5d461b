#include "sim/material.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "sim/contact_registry.hpp"

namespace rheo::sim {
namespace {

void require(bool ok, const std::string& source, const std::string& field, const std::string& what) {
  if (!ok) throw InputError(InputLocation{source, 0, field}, what);
}

std::string num(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

}  // namespace

double stiffness_number(const Material& material, const Numerics& n, double normal_stress_Pa) {
  // Of the grains as the contact parts see them: after softening (a stage-material part), if any.
  const Material m = material.extra_parts.empty() ? material : adjusted_material(material);
  const double youngs = 2.0 * m.shear_modulus_Pa * n.stiffness_scale * (1.0 + m.poisson);
  return std::pow(youngs / ((1.0 - m.poisson * m.poisson) * normal_stress_Pa), 2.0 / 3.0);
}

double stiffness_scale_for_kappa(const Material& m, double kappa, double normal_stress_Pa) {
  const Numerics unscaled;
  const double kappa_full = stiffness_number(m, unscaled, normal_stress_Pa);
  return std::pow(kappa / kappa_full, 1.5);
}

double estimated_layer_height_mm(const Cell& c) {
  const double mean_r = c.diameter_mean_mm / 2, sd_r = c.diameter_sd_mm / 2;
  const double area_per_grain = M_PI * (mean_r * mean_r + sd_r * sd_r);
  return c.particles * area_per_grain / (0.84 * c.strip_length_mm);
}

void validate(const SimulationConfig& config, const std::string& source) {
  const Material& m = config.material;
  const Cell& c = config.cell;
  const Numerics& n = config.numerics;
  const Protocol& p = config.protocol;
  auto positive = [&](double v, const char* field) {
    require(std::isfinite(v) && v > 0, source, field, "expected a positive number, got " + num(v));
  };
  auto non_negative = [&](double v, const char* field) {
    require(std::isfinite(v) && v >= 0, source, field, "expected a number >= 0, got " + num(v));
  };
  positive(m.density_kg_m3, "density");
  positive(m.shear_modulus_Pa, "shear-modulus-Pa");
  require(std::isfinite(m.poisson) && m.poisson > -1 && m.poisson < 0.5, source, "poisson",
          "expected a Poisson ratio in (-1, 0.5), got " + num(m.poisson));
  non_negative(m.friction, "mu");
  non_negative(m.rolling_friction, "mu-rol");
  require(
      m.rolling_model == "eq16" || m.rolling_model == "ai_a" || m.rolling_model == "ai_c" || m.rolling_model == "none",
      source, "rolling-model", "expected one of eq16, ai_a, ai_c, none, got '" + m.rolling_model + "'");
  non_negative(m.rolling_damping, "rolling-damping");
  require(std::isfinite(m.local_damping) && m.local_damping >= 0 && m.local_damping < 1, source, "damping",
          "expected a local damping coefficient C in [0, 1), got " + num(m.local_damping));
  require(std::isfinite(m.restitution) && m.restitution > 0 && m.restitution <= 1, source, "restitution",
          "expected a restitution coefficient in (0, 1], got " + num(m.restitution));
  const auto known = registered_contact_parts();
  for (const auto& name : m.extra_parts) {
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    require(std::find(known.begin(), known.end(), name) != known.end(), source, "extra-parts",
            "unknown contact part '" + name + "'; known parts: " + list);
  }
  // Moist grains (sim/moist_parts.hpp): the ranges where the laws were fitted or make sense.
  auto in_range = [&](double v, double lo, double hi, bool lo_open, bool hi_open, const char* field,
                      const std::string& why) {
    const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    require(ok, source, field,
            std::string("expected ") + why + " in " + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
                (hi_open ? ")" : "]") + ", got " + num(v));
  };
  in_range(m.moisture_pct, 0, 60, false, true, "moisture-pct", "a wet-basis moisture content in % w/w");
  in_range(m.bound_water_pct, 0, 100, false, true, "bound-water-pct",
           "a bound (monolayer) water content in g per 100 g dry solid");
  in_range(m.wet_contacts, 1, 12, false, false, "wet-contacts", "a number of wet contacts per grain");
  in_range(m.liquid_density_kg_m3, 500, 2000, false, false, "liquid-density", "a liquid density in kg/m3");
  // Willett et al. (2000) fitted V/R^3 up to about 0.1 (f_V 4/3 pi = 0.42 at 0.1): beyond it the
  // bridges merge (funicular state) and the pendular law does not hold.
  in_range(m.bridge_volume_fraction, 0, 0.1, false, false, "bridge-volume-fraction",
           "a bridge volume over the grain's volume (0 = from the moisture, pendular state up to 0.1)");
  in_range(m.surface_tension_N_m, 0, 0.5, false, false, "surface-tension", "a surface tension in N/m");
  in_range(m.contact_angle_deg, 0, 90, false, true, "contact-angle-deg",
           "a contact angle in degrees (a wetting liquid, cos(theta) > 0)");
  in_range(m.formation_time_s, 0, 100, false, false, "formation-time-s", "a bridge formation time in s (0 = instant)");
  in_range(m.viscosity_Pa_s, 0, 1e4, false, false, "viscosity-Pa-s", "a liquid viscosity in Pa s");
  in_range(m.lubrication_min_gap_m, 0, 1e-4, true, false, "lubrication-min-gap-m",
           "a roughness cut-off h_min in m (0.1-1 um is typical)");
  in_range(m.friction_mu_static, 0, 10, false, false, "friction-mu-static", "a static friction coefficient");
  in_range(m.friction_v_c_m_s, 0, 100, true, false, "friction-v-c", "a friction transition speed in m/s");
  in_range(m.softening_temperature_K, 0, 1000, true, false, "softening-temperature-K", "a grain temperature in K");
  in_range(m.tg_solid_K, 0, 1000, true, false, "tg-solid-K", "a glass transition of the dry solid in K");
  in_range(m.tg_water_K, 0, 1000, true, false, "tg-water-K", "a glass transition of water in K");
  in_range(m.gordon_taylor_k, 0, 100, true, false, "gordon-taylor-k", "a Gordon-Taylor constant k");
  in_range(m.softening_width_K, 0, 200, true, false, "softening-width-K", "a Fermi width a_T in K");
  in_range(m.stiffness_ratio_rubbery, 0, 1, true, false, "stiffness-ratio-rubbery",
           "a rubbery-to-glassy stiffness ratio");
  in_range(m.friction_ratio_rubbery, 0, 1, true, false, "friction-ratio-rubbery", "a rubbery-to-glassy friction ratio");

  require(c.particles > 0, source, "particles",
          "expected a positive particle count, got " + std::to_string(c.particles));
  positive(c.diameter_min_mm, "diameter-min-mm");
  positive(c.diameter_max_mm, "diameter-max-mm");
  require(
      c.diameter_max_mm >= c.diameter_min_mm, source, "diameter-max-mm",
      "expected diameter-max-mm >= diameter-min-mm (" + num(c.diameter_min_mm) + "), got " + num(c.diameter_max_mm));
  require(c.diameter_mean_mm >= c.diameter_min_mm && c.diameter_mean_mm <= c.diameter_max_mm, source,
          "diameter-mean-mm",
          "expected a mean diameter inside [" + num(c.diameter_min_mm) + ", " + num(c.diameter_max_mm) + "] mm, got " +
              num(c.diameter_mean_mm));
  non_negative(c.diameter_sd_mm, "diameter-sd-mm");
  positive(c.thickness_mm, "thickness-mm");
  positive(c.strip_length_mm, "strip-length-mm");
  require(c.strip_length_mm >= 3.5 * (c.diameter_max_mm * 1.2), source, "strip-length-mm",
          "expected a strip at least 4.2 maximum diameters long (" + num(4.2 * c.diameter_max_mm) +
              " mm) for the periodic neighbour cells, got " + num(c.strip_length_mm));
  positive(c.normal_stress_Pa, "normal-stress-Pa");
  non_negative(c.gravity_m_s2, "gravity");
  positive(c.lid_mass_factor, "lid-mass-factor");
  non_negative(c.min_layer_diameters, "min-layer-diameters");
  const double layer = estimated_layer_height_mm(c);
  require(layer >= c.min_layer_diameters * c.diameter_mean_mm, source, "particles",
          std::to_string(c.particles) + " particles settle into a layer of about " + num(layer) +
              " mm = " + num(layer / c.diameter_mean_mm) + " diameters over a " + num(c.strip_length_mm) +
              " mm strip; expected at least " + num(c.min_layer_diameters) + " diameters: give at least " +
              std::to_string(
                  static_cast<int>(std::ceil(c.particles * c.min_layer_diameters * c.diameter_mean_mm / layer))) +
              " particles");

  require(std::isfinite(n.stiffness_scale) && n.stiffness_scale > 0 && n.stiffness_scale <= 1, source,
          "stiffness-scale", "expected a stiffness scale in (0, 1], got " + num(n.stiffness_scale));
  const double kappa = stiffness_number(m, n, c.normal_stress_Pa);
  require(n.force || kappa >= n.kappa_min, source, "stiffness-scale",
          "stiffness scale " + num(n.stiffness_scale) + " gives kappa = " + num(kappa) +
              ", below the rigid limit kappa >= " + num(n.kappa_min) +
              " (overlaps would exceed d/kappa); raise the scale or give --force");
  require(n.time_step_fraction > 0 && n.time_step_fraction <= 1, source, "dt-fraction",
          "expected a time-step fraction in (0, 1], got " + num(n.time_step_fraction));
  positive(n.force_scale, "force-scale");
  positive(n.skin_fraction, "skin-fraction");
  // Above half the radius two disks are more inside each other than not: no contact law holds there.
  require(std::isfinite(n.max_overlap_fraction) && n.max_overlap_fraction > 0 && n.max_overlap_fraction <= 0.5, source,
          "max-overlap-fraction",
          "expected a fraction of the smaller radius in (0, 0.5], got " + num(n.max_overlap_fraction));
  require(n.threads >= 1 && n.threads <= 256, source, "threads",
          "expected 1..256 threads, got " + std::to_string(n.threads));

  non_negative(p.settle_time_s, "settle-time-s");
  positive(p.settle_gravity_factor, "settle-gravity-factor");
  non_negative(p.compaction_time_s, "compaction-time-s");
  non_negative(p.transient_strain, "transient-strain");
  require(std::isfinite(p.balance_tolerance) && p.balance_tolerance > 0 && p.balance_tolerance < 1, source,
          "balance-tolerance", "expected a fraction in (0, 1), got " + num(p.balance_tolerance));
  require(std::isfinite(p.max_spin_up_strain) && p.max_spin_up_strain >= 0 && p.max_spin_up_strain <= 1000, source,
          "max-spin-up-strain", "expected a strain in [0, 1000], got " + num(p.max_spin_up_strain));
  require(p.spin_up == "rescale" || p.spin_up == "none", source, "spin-up",
          "expected rescale or none, got '" + p.spin_up + "'");
  positive(p.sample_strain, "sample-strain");
  require(p.steady_count >= 2, source, "steady-count",
          "expected at least 2 successive values, got " + std::to_string(p.steady_count));
  positive(p.steady_tolerance, "steady-tolerance");
  require(p.max_strain > p.transient_strain + p.sample_strain * p.steady_count, source, "max-strain",
          "expected max-strain above transient-strain + steady-count * sample-strain (" +
              num(p.transient_strain + p.sample_strain * p.steady_count) + "), got " + num(p.max_strain));
  positive(p.profile_interval_strain, "profile-interval-strain");
  require(std::isfinite(p.target_se) && p.target_se >= 0 && p.target_se < 1, source, "target-se",
          "expected a relative standard error of tau/sigma in (0, 1) (0 = off), got " + num(p.target_se));
  positive(p.se_bin_strain, "se-bin-strain");
}

}  // namespace rheo::sim
