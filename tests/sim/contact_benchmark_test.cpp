// Contact-level benchmarks after Chung & Ooi (2011), Granular Matter 13:643, run by one generic
// runner from the data files in contact_benchmarks/: each file names a scenario, its inputs, and
// the expected values with their tolerance and the closed form they come from.
#include <toml++/toml.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "sim/contact_parts.hpp"
#include "sim/contact_registry.hpp"
#include "sim/dem_system.hpp"
#include "sim/shear_walls.hpp"

namespace fs = std::filesystem;
using namespace rheo::sim;

namespace {

double number(const toml::table& t, const std::string& path) {
  const auto v = t.at_path(path).value<double>();
  if (!v) throw std::runtime_error("benchmark file: missing number '" + path + "'");
  return *v;
}
double number_or(const toml::table& t, const std::string& path, double fallback) {
  return t.at_path(path).value<double>().value_or(fallback);
}

struct Bench {
  Material material;
  double thickness_m = 0;
  double time_step_s = 0;
};

Bench read_common(const toml::table& t) {
  Bench b;
  const double youngs = number(t, "material.youngs_modulus_Pa");
  b.material.poisson = number(t, "material.poisson");
  b.material.shear_modulus_Pa = youngs / (2 * (1 + b.material.poisson));
  b.material.density_kg_m3 = number(t, "material.density_kg_m3");
  b.material.restitution = number_or(t, "material.restitution", 1.0);
  b.material.friction = number_or(t, "material.friction", 0.0);
  b.material.rolling_friction = number_or(t, "material.rolling_friction", 0.0);
  b.material.rolling_model = t.at_path("material.rolling_model").value<std::string>().value_or("none");
  b.material.rolling_damping = number_or(t, "material.rolling_damping", 0.3);
  if (const auto* parts = t.at_path("material.extra_parts").as_array())
    for (const auto& name : *parts) b.material.extra_parts.push_back(name.value<std::string>().value());
  // The moist-grain parameters (sim/moist_parts.hpp), under the names of their Material fields.
  Material& m = b.material;
  const std::pair<const char*, double*> moist[] = {
      {"moisture_pct", &m.moisture_pct},
      {"bound_water_pct", &m.bound_water_pct},
      {"wet_contacts", &m.wet_contacts},
      {"liquid_density_kg_m3", &m.liquid_density_kg_m3},
      {"bridge_volume_fraction", &m.bridge_volume_fraction},
      {"surface_tension_N_m", &m.surface_tension_N_m},
      {"contact_angle_deg", &m.contact_angle_deg},
      {"formation_time_s", &m.formation_time_s},
      {"viscosity_Pa_s", &m.viscosity_Pa_s},
      {"lubrication_min_gap_m", &m.lubrication_min_gap_m},
      {"friction_mu_static", &m.friction_mu_static},
      {"friction_v_c_m_s", &m.friction_v_c_m_s},
      {"softening_temperature_K", &m.softening_temperature_K},
      {"tg_solid_K", &m.tg_solid_K},
      {"tg_water_K", &m.tg_water_K},
      {"gordon_taylor_k", &m.gordon_taylor_k},
      {"softening_width_K", &m.softening_width_K},
      {"stiffness_ratio_rubbery", &m.stiffness_ratio_rubbery},
      {"friction_ratio_rubbery", &m.friction_ratio_rubbery},
  };
  for (const auto& [key, field] : moist) *field = number_or(t, std::string("material.") + key, *field);
  return b;
}

// The automatic step of the law, for the lightest pair and largest force the file states.
double automatic_step(const ContactLaw& law, const toml::table& t, const Particles& p) {
  ContactScale s;
  double m_min = 1e300, r_max = 0, i_min = 1e300;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p.role[k] != Role::flow) continue;
    m_min = std::min(m_min, p.mass_kg[k]);
    r_max = std::max(r_max, p.radius_m[k]);
    i_min = std::min(i_min, p.inertia_kgm2[k] + p.mass_kg[k] * p.radius_m[k] * p.radius_m[k]);
  }
  s.mass_eff_min_kg = m_min / (p.size() == 2 && p.role[1] == Role::flow ? 2.0 : 1.0);
  s.radius_eff_max_m = r_max;
  s.rolling_inertia_min_kgm2 = i_min / 2;
  s.force_max_N = number(t, "numerics.force_max_N");
  return number(t, "numerics.time_step_fraction") * law.critical_time_step_s(s);
}

DemOptions options(double dt) {
  DemOptions o;
  o.time_step_s = dt;
  o.skin_m = 0;
  o.max_overlap_fraction = 0.5;
  return o;
}

using Results = std::map<std::string, double>;

// Two equal disks meet head-on at +-v/2 (or a disk meets a fixed wall disk at v).
Results normal_impact(const toml::table& t) {
  Bench b = read_common(t);
  const double r = number(t, "setup.radius_m");
  const double v = number(t, "setup.relative_speed_m_s");
  const double thickness = number(t, "setup.thickness_m");
  const double wall_radius = number_or(t, "setup.wall_radius_m", 0);
  Particles p;
  if (wall_radius > 0) {
    p.add(0, r + 1e-9 * r, r, b.material.density_kg_m3, thickness, Role::flow);
    p.add(0, -wall_radius, wall_radius, b.material.density_kg_m3, thickness, Role::fixed);
    p.vy_m_s[0] = -v;
  } else {
    p.add(0, r * (1 + 1e-9), r, b.material.density_kg_m3, thickness, Role::flow);
    p.add(0, -r * (1 + 1e-9), r, b.material.density_kg_m3, thickness, Role::flow);
    p.vy_m_s[0] = -v / 2;
    p.vy_m_s[1] = v / 2;
  }
  ContactLaw law = build_contact_law(b.material);
  const double dt = automatic_step(law, t, p);
  DemSystem dem(std::move(p), Box{0, false}, std::move(law), options(dt));
  Results out;
  double peak_force = 0, max_overlap = 0, touching_steps = 0;
  bool touched = false;
  const auto kinetic_J = [](const Particles& q) {
    double e = 0;
    for (std::size_t k = 0; k < q.size(); ++k)
      if (q.role[k] == Role::flow)
        e += 0.5 * q.mass_kg[k] * (q.vx_m_s[k] * q.vx_m_s[k] + q.vy_m_s[k] * q.vy_m_s[k]) +
             0.5 * q.inertia_kgm2[k] * q.spin_rad_s[k] * q.spin_rad_s[k];
    return e;
  };
  const double kinetic_before_J = kinetic_J(dem.particles());
  // A law with a range (a liquid bridge) still acts after the grains part: run until the gap is
  // beyond it (for contact-only laws, until they part, as before).
  const double reach_m =
      dem.law().range_m(r * (wall_radius > 0 ? wall_radius : r) / (r + (wall_radius > 0 ? wall_radius : r)));
  for (int k = 0; k < 10'000'000; ++k) {
    dem.step();
    const auto& q = dem.particles();
    const double overlap = q.radius_m[0] + q.radius_m[1] - std::hypot(q.x_m[0] - q.x_m[1], q.y_m[0] - q.y_m[1]);
    if (overlap > 0) {
      touched = true;
      touching_steps += 1;
      max_overlap = std::max(max_overlap, overlap);
      peak_force = std::max(peak_force, std::abs(q.fy_N[0]));
    } else if (touched && -overlap >= reach_m) {
      break;
    }
  }
  const auto& q = dem.particles();
  out["energy_lost_J"] = kinetic_before_J - kinetic_J(q);
  out["contact_duration_s"] = touching_steps * dt;
  out["peak_force_N"] = peak_force;
  out["max_overlap_m"] = max_overlap;
  out["restitution"] = (q.vy_m_s[0] - q.vy_m_s[1]) / v;
  out["time_step_s"] = dt;
  return out;
}

// A disk hits a fixed wall disk of large radius at `speed` and `angle_deg` from the normal.
Results oblique_impact(const toml::table& t) {
  Bench b = read_common(t);
  const double r = number(t, "setup.radius_m");
  const double speed = number(t, "setup.speed_m_s");
  const double angle = number(t, "setup.angle_deg") * M_PI / 180;
  const double thickness = number(t, "setup.thickness_m");
  const double wall_radius = number(t, "setup.wall_radius_m");
  Particles p;
  p.add(0, r * (1 + 1e-9), r, b.material.density_kg_m3, thickness, Role::flow);
  p.add(0, -wall_radius, wall_radius, b.material.density_kg_m3, thickness, Role::fixed);
  p.vx_m_s[0] = speed * std::sin(angle);
  p.vy_m_s[0] = -speed * std::cos(angle);
  ContactLaw law = build_contact_law(b.material);
  const double dt = automatic_step(law, t, p);
  DemSystem dem(std::move(p), Box{0, false}, std::move(law), options(dt));
  bool touched = false;
  for (int k = 0; k < 10'000'000; ++k) {
    dem.step();
    const auto& q = dem.particles();
    const double overlap = q.radius_m[0] + q.radius_m[1] - std::hypot(q.x_m[0] - q.x_m[1], q.y_m[0] - q.y_m[1]);
    if (overlap > 0)
      touched = true;
    else if (touched)
      break;
  }
  const auto& q = dem.particles();
  Results out;
  out["rebound_tangential_velocity_m_s"] = q.vx_m_s[0];
  out["rebound_normal_velocity_m_s"] = q.vy_m_s[0];
  out["rebound_spin_rad_s"] = q.spin_rad_s[0];
  out["rebound_angle_deg"] = std::atan2(q.vx_m_s[0], q.vy_m_s[0]) * 180 / M_PI;
  out["restitution"] = q.vy_m_s[0] / (speed * std::cos(angle));
  return out;
}

// A disk resting on a large fixed wall disk under gravity, launched at v0 with spin w0; runs for
// `duration_s` and reports the motion.
Results on_wall(const toml::table& t) {
  Bench b = read_common(t);
  const double r = number(t, "setup.radius_m");
  const double thickness = number(t, "setup.thickness_m");
  const double wall_radius = number(t, "setup.wall_radius_m");
  const double g = number(t, "setup.gravity_m_s2");
  const double v0 = number(t, "setup.velocity_m_s");
  const double w0 = number(t, "setup.spin_rad_s");
  const double duration = number(t, "setup.duration_s");
  const double probe_time_s = number_or(t, "setup.probe_time_s", 0);
  double probe_velocity = 0, probe_slip = 0;
  Particles p;
  p.add(0, 0, r, b.material.density_kg_m3, thickness, Role::flow);
  p.add(0, -wall_radius, wall_radius, b.material.density_kg_m3, thickness, Role::fixed);
  // Start at the static Hertz overlap under the disk's weight: no bounce.
  const auto e = elastic_pair(b.material.shear_modulus_Pa, b.material.poisson);
  const double r_eff = r * wall_radius / (r + wall_radius);
  const double overlap = std::pow(p.mass_kg[0] * g / (4.0 / 3.0 * e.youngs_eff_Pa * std::sqrt(r_eff)), 2.0 / 3.0);
  p.y_m[0] = r - overlap;
  p.vx_m_s[0] = v0;
  p.spin_rad_s[0] = w0;
  ContactLaw law = build_contact_law(b.material);
  const double dt = automatic_step(law, t, p);
  DemSystem dem(std::move(p), Box{0, false}, std::move(law), options(dt));
  dem.add_particle_part(std::make_unique<Gravity>(g));
  Results out;
  double slip_end = -1, stop_time = -1;
  const auto steps = static_cast<long>(duration / dt);
  // The mean velocity over the last fifth of the run: a stuck contact's undamped tangential
  // spring rings, so one final value carries its oscillation.
  double late_sum = 0;
  long late_count = 0;
  for (long k = 0; k < steps; ++k) {
    dem.step();
    const auto& q = dem.particles();
    const double slip = q.vx_m_s[0] + q.spin_rad_s[0] * r;
    if (slip_end < 0 && std::abs(slip) < 1e-3 * std::abs(v0)) slip_end = dem.time_s();
    if (stop_time < 0 && q.vx_m_s[0] < 1e-3 * v0) stop_time = dem.time_s();
    if (k >= steps - steps / 5) {
      late_sum += q.vx_m_s[0];
      ++late_count;
    }
    if (probe_time_s > 0 && dem.time_s() <= probe_time_s) {
      probe_velocity = q.vx_m_s[0];
      probe_slip = slip;
    }
  }
  const auto& q = dem.particles();
  out["final_velocity_m_s"] = q.vx_m_s[0];
  out["late_mean_velocity_m_s"] = late_sum / static_cast<double>(std::max(late_count, 1L));
  out["final_spin_rad_s"] = q.spin_rad_s[0];
  out["slip_end_time_s"] = slip_end;
  out["stop_time_s"] = stop_time;
  out["distance_m"] = q.x_m[0];
  if (probe_time_s > 0) {
    out["velocity_at_probe_m_s"] = probe_velocity;
    out["slip_at_probe_m_s"] = probe_slip;
  }
  return out;
}

// A grain driven at a constant speed along the line of centres against a grain held in place
// (infinitely heavy), from start_gap_m to turn_gap_m (< 0: an overlap) and back out to end_gap_m,
// at a fixed time step: the contact force as a function of the gap on the way in and out, read by
// linear interpolation at the sampled gaps, the gap at which the force vanishes on the way out
// (a bridge's rupture), and the work lost over the cycle, -(integral of F_n d gap).
Results driven_pair(const toml::table& t) {
  Bench b = read_common(t);
  const double r = number(t, "setup.radius_m");
  const double other_r = number_or(t, "setup.wall_radius_m", r);
  const double thickness = number(t, "setup.thickness_m");
  const double speed = number(t, "setup.speed_m_s");
  const double start_gap = number(t, "setup.start_gap_m");
  const double turn_gap = number(t, "setup.turn_gap_m");
  const double end_gap = number(t, "setup.end_gap_m");
  Particles p;
  // The driven grain moves as a bottom-wall grain (its velocity prescribed exactly); the other
  // is a flowing grain so that the pair is listed, made heavy enough not to move.
  p.add(-(r + other_r + start_gap), 0, r, b.material.density_kg_m3, thickness, Role::bottom_wall);
  p.add(0, 0, other_r, b.material.density_kg_m3, thickness, Role::flow);
  p.set_mass(1, 1e30);
  ContactLaw law = build_contact_law(b.material);
  const double dt = number(t, "numerics.time_step_s");
  DemSystem dem(std::move(p), Box{0, false}, std::move(law), options(dt));
  auto wall = std::make_unique<SlidingWall>(std::vector<std::size_t>{0});
  SlidingWall& driven = *wall;
  dem.add_boundary(std::move(wall));
  struct Record {
    int phase;  // 0 in, 1 out
    double gap_m, force_N;
  };
  std::vector<Record> records;
  int phase = 0;
  driven.set_velocity_x(speed);
  for (long k = 0; k < 100'000'000; ++k) {
    dem.step();
    const auto& q = dem.particles();
    const double gap = q.x_m[1] - q.x_m[0] - r - other_r;
    // n points from grain 1 to grain 0 (-x): the repulsive normal force on 0 is -f_x.
    records.push_back({phase, gap, -q.fx_N[0]});
    if (phase == 0 && gap <= turn_gap) {
      phase = 1;
      driven.set_velocity_x(-speed);
    } else if (phase == 1 && gap >= end_gap) {
      break;
    }
  }
  Results out;
  double lost = 0, rupture = -1, peak_attraction = 0;
  for (std::size_t k = 1; k < records.size(); ++k) {
    const Record &a = records[k - 1], &c = records[k];
    lost -= 0.5 * (a.force_N + c.force_N) * (c.gap_m - a.gap_m);
    if (c.phase == 1 && a.phase == 1 && a.force_N != 0 && c.force_N == 0 && a.gap_m > 0)
      rupture = 0.5 * (a.gap_m + c.gap_m);
    peak_attraction = std::max(peak_attraction, -c.force_N);
  }
  out["energy_lost_J"] = lost;
  out["rupture_gap_m"] = rupture;
  out["peak_attraction_N"] = peak_attraction;
  if (const auto* samples = t.at_path("setup.samples").as_array()) {
    for (const auto& node : *samples) {
      const auto& sample = *node.as_table();
      const std::string name = sample["name"].value<std::string>().value();
      const int want = sample["phase"].value<std::string>().value() == "out" ? 1 : 0;
      const double gap = sample["gap_m"].value<double>().value();
      for (std::size_t k = 1; k < records.size(); ++k) {
        const Record &a = records[k - 1], &c = records[k];
        if (a.phase != want || c.phase != want) continue;
        if ((a.gap_m - gap) * (c.gap_m - gap) > 0) continue;
        const double w = (gap - a.gap_m) / (c.gap_m - a.gap_m);
        out[name] = a.force_N + w * (c.force_N - a.force_N);
        break;
      }
    }
  }
  return out;
}

// The constants the parts are made from after the parts of stage `material` (softening) changed
// them: factors on the stiffness and on the friction coefficient.
Results adjusted_constants(const toml::table& t) {
  const Bench b = read_common(t);
  const Material m = adjusted_material(b.material);
  Results out;
  out["stiffness_factor"] = m.shear_modulus_Pa / b.material.shear_modulus_Pa;
  out["friction_factor"] = m.friction / b.material.friction;
  return out;
}

Results run(const toml::table& t) {
  const auto scenario = t["scenario"].value<std::string>().value_or("");
  if (scenario == "normal_impact") return normal_impact(t);
  if (scenario == "oblique_impact") return oblique_impact(t);
  if (scenario == "on_wall") return on_wall(t);
  if (scenario == "driven_pair") return driven_pair(t);
  if (scenario == "adjusted_constants") return adjusted_constants(t);
  throw std::runtime_error("benchmark file: unknown scenario '" + scenario + "'");
}

}  // namespace

TEST_CASE("contact benchmarks from data files match their closed forms", "[sim][contact]") {
  const fs::path dir = fs::path(RHEO_SOURCE_DIR) / "tests/sim/contact_benchmarks";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    ++files;
    const toml::table t = toml::parse_file(entry.path().string());
    const Results got = run(t);
    const auto* expect = t["expect"].as_table();
    REQUIRE(expect != nullptr);
    for (const auto& [key, node] : *expect) {
      const auto& row = *node.as_table();
      const std::string name(key.str());
      INFO(entry.path().filename().string()
           << ": " << name << " (" << row["formula"].value<std::string>().value_or("") << ")");
      REQUIRE(got.count(name) == 1);
      const double expected = row["value"].value<double>().value();
      const double rel = row["rel_tol"].value<double>().value_or(0);
      const double abs_tol = row["abs_tol"].value<double>().value_or(0);
      CAPTURE(got.at(name), expected, rel, abs_tol);
      std::printf("%-32s %-34s got %-13.6g expected %-13.6g error %+.3f %% (got %.17g)\n",
                  entry.path().filename().string().c_str(), name.c_str(), got.at(name), expected,
                  expected != 0 ? 100 * (got.at(name) - expected) / expected : 0.0, got.at(name));
      CHECK(std::abs(got.at(name) - expected) <= std::max(rel * std::abs(expected), abs_tol));
    }
  }
  CHECK(files >= 5);
}
