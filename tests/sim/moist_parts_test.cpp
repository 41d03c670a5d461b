// The moist-grain contact parts (sim/moist_parts.hpp) against hand-computed values: the capillary
// force at contact in our radius convention, hysteresis and formation, the bridge volume from the
// moisture, the lubrication dashpot and its time step, the rate-dependent friction replacing
// Coulomb, the softening factors and their effect on the law; bad values refused; and a short
// strip where strong bridges raise tau/sigma.
#include "sim/moist_parts.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "sim/contact_registry.hpp"
#include "sim/material_file.hpp"
#include "sim/shear_cell.hpp"

using namespace rheo::sim;
using Catch::Detail::Approx;

namespace {

Material wet(double gamma_N_m, double theta_deg, double volume_fraction) {
  Material m;
  m.surface_tension_N_m = gamma_N_m;
  m.contact_angle_deg = theta_deg;
  m.bridge_volume_fraction = volume_fraction;
  return m;
}

std::string error_of(const SimulationConfig& c) {
  try {
    validate(c, "test.toml");
  } catch (const rheo::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE(
    "moist contact parts: capillary_willett: F0 = 2 pi R_h Gamma cos(theta) with R_h = 2R* (pi d Gamma cos for equal "
    "grains)",
    "[sim][contact][moist]") {
  const Material m = wet(0.072, 30, 0.01);
  const CapillaryWillett bridge(bridge_liquid(m), m.surface_tension_N_m, 0);
  // Two equal grains of r = 90 um: R* = 45 um, R_h = 90 um;
  // F0 = 2 pi * 9e-5 * 0.072 * cos(30 deg) = 3.52602e-5 N = pi d Gamma cos(theta), d = 0.18 mm.
  CHECK(bridge.force_at_contact_N(45e-6) == Approx(3.52602e-5).epsilon(1e-5));
  CHECK(bridge.force_at_contact_N(45e-6) == Approx(M_PI * 180e-6 * 0.072 * std::cos(M_PI / 6)).epsilon(1e-12));
  // Not the other convention (2 pi R* Gamma cos theta), which is half of it.
  CHECK(bridge.force_at_contact_N(45e-6) == Approx(2 * (2 * M_PI * 45e-6 * 0.072 * std::cos(M_PI / 6))).epsilon(1e-12));
  // A grain on a flat wall: R* = r, the sphere-plane value 4 pi r Gamma cos(theta) (Derjaguin).
  CHECK(bridge.force_at_contact_N(90e-6) == Approx(4 * M_PI * 90e-6 * 0.072 * std::cos(M_PI / 6)).epsilon(1e-12));
  // The range is the rupture gap of Lian et al. (1993): (1 + theta/2) V^(1/3),
  // V = 0.01 * 4/3 pi (9e-5)^3 = 3.05363e-14 m3, V^(1/3) = 3.12564e-5 m, s_c = 3.94393e-5 m.
  CHECK(bridge.range_m(45e-6) == Approx(3.94393e-5).epsilon(1e-5));
}

TEST_CASE("moist contact parts: capillary_willett forms on contact, holds across the gap, breaks beyond s_c, ages",
          "[sim][contact][moist]") {
  Material m = wet(0.072, 0, 0.01);
  m.formation_time_s = 1e-3;
  CapillaryWillett bridge(bridge_liquid(m), m.surface_tension_N_m, m.formation_time_s);
  bridge.assign_history_slot(1);
  const double r_eff = 45e-6, s_c = bridge.range_m(r_eff);
  ContactGeometry g;
  g.radius_eff_m = r_eff;
  g.time_step_s = 1e-3;  // one step of one formation time
  ContactHistory h;
  auto force_at = [&](double gap_m) {
    ContactForce f;
    g.overlap_m = -gap_m;
    bridge.apply(g, h, f);
    return f.normal_N;
  };
  CHECK(force_at(0.5 * s_c) == 0);  // approaching: no bridge yet
  CHECK(h.extra[1] == 0);
  const double f0 = bridge.force_at_contact_N(r_eff);
  // Touching: formed, age one formation time: F0 (1 - 1/e).
  CHECK(force_at(-1e-9) == Approx(-f0 * (1 - std::exp(-1.0))).epsilon(1e-12));
  CHECK(h.extra[1] == 1);
  CHECK(h.extra[2] == Approx(1e-3));
  // Parting: still there at 0.5 s_c, age 2 tau_f: F(s) (1 - e^-2).
  CHECK(force_at(0.5 * s_c) == Approx(-bridge.force_N(r_eff, 0.5 * s_c) * (1 - std::exp(-2.0))).epsilon(1e-12));
  CHECK(force_at(1.01 * s_c) == 0);  // broken
  CHECK(h.extra[1] == 0);
  CHECK(h.extra[2] == 0);
  CHECK(force_at(0.5 * s_c) == 0);  // and it does not come back without a new contact
}

TEST_CASE("moist contact parts: bridge volume from the moisture content (catalogue A1)", "[sim][moist]") {
  Material m;
  m.density_kg_m3 = 1450;
  m.moisture_pct = 14;       // wet basis: X = 0.14 / 0.86 = 0.162791 kg/kg dry
  m.bound_water_pct = 11.8;  // GAB monolayer of semolina, dry basis
  m.wet_contacts = 4;
  // f_V = 2 (1450/1000) (0.162791 - 0.118) / 4 = 0.0324733
  CHECK(bridge_volume_fraction(m) == Approx(0.0324733).epsilon(1e-5));
  m.moisture_pct = 10;  // X = 0.1111 < X_b: all water bound, no bridges
  CHECK(bridge_volume_fraction(m) == 0);
  m.bridge_volume_fraction = 0.02;  // given directly: wins
  CHECK(bridge_volume_fraction(m) == 0.02);
}

TEST_CASE("moist contact parts: bridge_viscous: Pitois squeeze force, Goldman-Cox-Brenner shear, cut-off and time step",
          "[sim][contact][moist]") {
  Material m = wet(0.072, 30, 0.01);
  m.viscosity_Pa_s = 0.1;
  m.lubrication_min_gap_m = 1e-7;
  const BridgeViscous lub(bridge_liquid(m), m.viscosity_Pa_s, m.lubrication_min_gap_m);
  const double r = 2.5e-4;  // R*; V = 0.01 * 4/3 pi (5e-4)^3 = 5.23599e-12 m3
  ContactGeometry g;
  g.radius_eff_m = r;
  g.overlap_m = -1e-5;
  g.normal_velocity_m_s = -1e-3;
  g.tangential_velocity_m_s = 2e-3;
  ContactHistory h;
  ContactForce f;
  lub.apply(g, h, f);
  // 6 pi 0.1 (2.5e-4)^2 (1e-3/1e-5) [1 - 1/sqrt(1 + 5.23599e-12/(pi 2.5e-4 1e-10))]^2 = 9.09074e-6 N
  CHECK(f.normal_N == Approx(9.09074e-6).epsilon(1e-5));
  // -6 pi 0.1 2.5e-4 2e-3 [(8/15) ln(25) + 0.9588] = -2.52163e-6 N
  CHECK(f.tangential_N ==
        Approx(-6 * M_PI * 0.1 * 2.5e-4 * 2e-3 * (8.0 / 15 * std::log(25.0) + 0.9588)).epsilon(1e-12));
  CHECK(f.tangential_N == Approx(-2.52163e-6).epsilon(1e-5));
  // Below h_min the gap is h_min; beyond s_c nothing.
  CHECK(lub.normal_coefficient_Ns_m(r, -1e-6) == lub.normal_coefficient_Ns_m(r, 1e-7));
  ContactForce far;
  g.overlap_m = -1.01 * bridge_liquid(m).rupture_gap_m(r);
  lub.apply(g, h, far);
  CHECK(far.normal_N == 0);
  CHECK(far.tangential_N == 0);
  // Time step: the smaller of m*/c_n and (m*/3)/c_t at h_min on the largest pair.
  ContactScale s;
  s.mass_eff_min_kg = 1e-6;
  s.radius_eff_max_m = r;
  const double cn = lub.normal_coefficient_Ns_m(r, 1e-7), ct = lub.tangential_coefficient_Ns_m(r, 1e-7);
  CHECK(lub.critical_time_step_s(s) == Approx(std::min(1e-6 / cn, 1e-6 / 3 / ct)));
}

TEST_CASE("moist contact parts: friction_rate replaces coulomb with mu_d + (mu_s - mu_d) exp(-v/v_c)",
          "[sim][contact][moist]") {
  Material m;
  m.friction = 0.2;
  m.friction_mu_static = 0.5;
  m.friction_v_c_m_s = 0.01;
  m.extra_parts = {"friction_rate"};
  ContactLaw law = build_contact_law(m);
  CHECK(law.part_names() == std::vector<std::string>{"hertz", "tsuji", "mindlin", "friction_rate", "rolling_eq16"});
  const auto* part = dynamic_cast<const RateFriction*>(law.find("friction_rate"));
  REQUIRE(part != nullptr);
  CHECK(part->coefficient(0) == Approx(0.5));
  CHECK(part->coefficient(-0.01) == Approx(0.2 + 0.3 / M_E));
  CHECK(part->coefficient(1.0) == Approx(0.2).margin(1e-12));
  ContactGeometry g;
  g.overlap_m = 1e-7;
  g.tangential_velocity_m_s = 0.01;
  ContactHistory h;
  h.tangential_force_N = 5;
  ContactForce f;
  f.normal_N = 10;
  f.tangential_N = 5;
  part->apply(g, h, f);
  CHECK(f.tangential_N == Approx(10 * (0.2 + 0.3 / M_E)));  // 3.10364 N
  CHECK(h.tangential_force_N == f.tangential_N);
  CHECK(f.sliding);
}

TEST_CASE("moist contact parts: softening: Gordon-Taylor Tg and the Fermi factors change the constants of the law",
          "[sim][contact][moist]") {
  Material m;
  m.extra_parts = {"softening"};
  m.moisture_pct = 13;
  // (0.87 * 410.6 + 4.3 * 0.13 * 136) / (0.87 + 4.3 * 0.13) = 433.244 / 1.429 = 303.181 K = 30.0 C
  CHECK(gordon_taylor_tg_K(m) == Approx(303.1812).epsilon(1e-6));
  const MoistureSoftening soft(m);
  // S = 1 / (1 + exp((293.15 - 303.1812) / 10)) = 0.731673; 0.1 + 0.9 S, 0.5 + 0.5 S
  CHECK(soft.stiffness_factor() == Approx(0.7585052).epsilon(1e-6));
  CHECK(soft.friction_factor() == Approx(0.8658362).epsilon(1e-6));
  const Material adjusted = adjusted_material(m);
  CHECK(adjusted.shear_modulus_Pa == Approx(m.shear_modulus_Pa * 0.7585052).epsilon(1e-6));
  CHECK(adjusted.friction == Approx(m.friction * 0.8658362).epsilon(1e-6));
  ContactLaw law = build_contact_law(m);
  CHECK(law.part_names() ==
        std::vector<std::string>{"softening", "hertz", "tsuji", "mindlin", "coulomb", "rolling_eq16"});
  // Hertz's step at a fixed force goes as E*^(-1/3): the softer grains get a longer step.
  Material dry = m;
  dry.extra_parts.clear();
  ContactScale s;
  s.mass_eff_min_kg = 1e-9;
  s.radius_eff_max_m = 5e-5;
  s.force_max_N = 1e-3;
  const double soft_dt = law.find("hertz")->critical_time_step_s(s);
  const double dry_dt = build_contact_law(dry).find("hertz")->critical_time_step_s(s);
  CHECK(soft_dt / dry_dt == Approx(std::pow(0.7585052, -1.0 / 3.0)).epsilon(1e-6));
  // kappa ~ E^(2/3) is that of the softened grains (what the overlap bound and --kappa see).
  const Numerics unscaled;
  CHECK(stiffness_number(m, unscaled, 8000) ==
        Approx(stiffness_number(dry, unscaled, 8000) * std::pow(0.7585052, 2.0 / 3.0)).epsilon(1e-6));
  CHECK(stiffness_number(m, unscaled, 8000) * std::pow(stiffness_scale_for_kappa(m, 1000, 8000), 2.0 / 3.0) ==
        Approx(1000).epsilon(1e-9));
}

TEST_CASE("moist contact parts: bad moist-grain values are refused naming the option and the range",
          "[sim][input][moist]") {
  SimulationConfig c;
  c.cell.strip_length_mm = 29.85;
  REQUIRE(error_of(c).empty());
  auto with = [&](auto set) {
    SimulationConfig bad = c;
    set(bad.material);
    return error_of(bad);
  };
  const std::string angle = with([](Material& m) { m.contact_angle_deg = 95; });
  CHECK(angle.find("contact-angle-deg") != std::string::npos);
  CHECK(angle.find("[0, 90)") != std::string::npos);
  CHECK(with([](Material& m) { m.surface_tension_N_m = -0.1; }).find("surface-tension") != std::string::npos);
  CHECK(with([](Material& m) { m.bridge_volume_fraction = 0.3; }).find("[0, 0.1]") != std::string::npos);
  CHECK(with([](Material& m) { m.moisture_pct = 70; }).find("moisture-pct") != std::string::npos);
  CHECK(with([](Material& m) { m.viscosity_Pa_s = NAN; }).find("viscosity-Pa-s") != std::string::npos);
  CHECK(with([](Material& m) { m.friction_v_c_m_s = 0; }).find("friction-v-c") != std::string::npos);
  CHECK(with([](Material& m) { m.formation_time_s = -1; }).find("formation-time-s") != std::string::npos);
  CHECK(with([](Material& m) { m.stiffness_ratio_rubbery = 1.5; }).find("stiffness-ratio-rubbery") !=
        std::string::npos);
}

TEST_CASE("moist contact parts: a material file takes the moist-grain keys and names the key of a bad value",
          "[sim][input][moist]") {
  SimulationConfig c;
  c.cell.strip_length_mm = 29.85;
  apply_material_text(R"([material]
extra-parts = ["capillary_willett", "bridge_viscous", "friction_rate", "softening"]
moisture-pct = 14.0
bound-water-pct = 11.8
surface-tension = 0.05
contact-angle-deg = 20.0
formation-time-s = 0.002
viscosity-Pa-s = 0.5
friction-mu-static = 0.6
friction-v-c = 0.03
)",
                      "wet.toml", c);
  CHECK(c.material.extra_parts.size() == 4);
  CHECK(c.material.moisture_pct == 14.0);
  CHECK(c.material.bound_water_pct == 11.8);
  CHECK(c.material.surface_tension_N_m == 0.05);
  CHECK(c.material.contact_angle_deg == 20.0);
  CHECK(c.material.formation_time_s == 0.002);
  CHECK(c.material.viscosity_Pa_s == 0.5);
  CHECK(c.material.friction_mu_static == 0.6);
  CHECK(c.material.friction_v_c_m_s == 0.03);
  CHECK(error_of(c).empty());
  const ContactLaw law = build_contact_law(c.material);
  CHECK(law.part_names() == std::vector<std::string>{"softening", "hertz", "tsuji", "mindlin", "friction_rate",
                                                     "rolling_eq16", "capillary_willett", "bridge_viscous"});
  apply_material_text("[material]\ncontact-angle-deg = 120.0\n", "wet.toml", c);
  const std::string e = error_of(c);
  CHECK(e.find("contact-angle-deg") != std::string::npos);
  CHECK(e.find("got 120") != std::string::npos);
  CHECK_THROWS_WITH(apply_material_text("[material]\nsurface-tension = \"high\"\n", "wet.toml", c),
                    Catch::Contains("surface-tension") && Catch::Contains("expected a number"));
}

TEST_CASE("moist contact parts: a strip with strong capillary bridges has a higher tau/sigma than the dry strip",
          "[sim][moist]") {
  auto run = [](bool bridges, int threads = 1) {
    SimulationConfig c;
    c.numerics.threads = threads;
    c.cell.particles = 160;
    c.cell.strip_length_mm = 2.0;
    c.cell.min_layer_diameters = 10;
    c.cell.normal_stress_Pa = 2000;
    c.numerics.stiffness_scale = stiffness_scale_for_kappa(c.material, 1000, c.cell.normal_stress_Pa);
    c.numerics.seed = 5;
    c.protocol.settle_time_s = 0.001;
    c.protocol.compaction_time_s = 0.001;
    c.protocol.transient_strain = 0.05;
    c.protocol.sample_strain = 0.01;
    c.protocol.max_strain = 0.3;
    if (bridges) {
      // Strong: F0 = pi d Gamma = pi 1.8e-4 0.3 = 1.7e-4 N against a typical contact force
      // sigma d t = 2000 * 1.8e-4 * 1.8e-4 = 6.5e-5 N (a Bond number of about 2.6).
      c.material.extra_parts = {"capillary_willett"};
      c.material.surface_tension_N_m = 0.3;
      c.material.contact_angle_deg = 0;
      c.material.bridge_volume_fraction = 0.02;
    }
    ShearCell cell(c);
    cell.settle();
    cell.compact();
    return cell.shear(100);
  };
  const RatePoint dry = run(false), moist = run(true), moist_2 = run(true, 2);
  INFO("dry tau/sigma " << dry.ratio << ", with bridges " << moist.ratio);
  CHECK(dry.ratio > 0.15);
  CHECK(moist.ratio > dry.ratio + 0.1);
  // The bridges' histories are per pair: two threads give the same run bit for bit.
  CHECK(moist_2.tau_Pa == moist.tau_Pa);
  CHECK(moist_2.sigma_Pa == moist.sigma_Pa);
}
