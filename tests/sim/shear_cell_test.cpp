// The shear cell on a small strip: bad input refused before work, seeds reproduce bit for bit
// (also across thread counts), blow-ups named, and the measurement helpers on known profiles.
#include "sim/shear_cell.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "sim/compare.hpp"
#include "sim/contact_registry.hpp"
#include "sim/curve.hpp"
#include "sim/material_file.hpp"
#include "sim/measurement.hpp"
#include "sim/steady_state.hpp"

using namespace rheo::sim;
using Catch::Detail::Approx;

namespace {

SimulationConfig small_strip() {
  SimulationConfig c;
  c.cell.particles = 160;
  c.cell.strip_length_mm = 2.0;
  c.cell.min_layer_diameters = 10;
  c.numerics.stiffness_scale = stiffness_scale_for_kappa(c.material, 1000, c.cell.normal_stress_Pa);
  c.protocol.settle_time_s = 0.001;
  c.protocol.compaction_time_s = 0.001;
  c.protocol.transient_strain = 0.05;
  c.protocol.sample_strain = 0.01;
  c.protocol.max_strain = 0.2;
  return c;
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

TEST_CASE("unphysical or inconsistent parameters are refused before any work", "[sim][input]") {
  CHECK(error_of(small_strip()).empty());
  auto c = small_strip();
  c.material.shear_modulus_Pa = -1;
  CHECK(error_of(c).find("shear-modulus-Pa") != std::string::npos);
  c = small_strip();
  c.material.friction = -0.1;
  CHECK(error_of(c).find("'mu'") != std::string::npos);
  c = small_strip();
  c.material.poisson = 0.5;
  CHECK(error_of(c).find("Poisson ratio in (-1, 0.5)") != std::string::npos);
  c = small_strip();
  c.material.poisson = -1.2;
  CHECK(error_of(c).find("poisson") != std::string::npos);
  c = small_strip();
  c.cell.min_layer_diameters = 20;  // 160 grains over 2 mm make ~13 diameters
  const auto thin = error_of(c);
  CHECK(thin.find("particles") != std::string::npos);
  CHECK(thin.find("expected at least 20 diameters") != std::string::npos);
  c = small_strip();
  c.numerics.stiffness_scale = 1e-4;  // kappa ~ 60
  const auto soft = error_of(c);
  CHECK(soft.find("below the rigid limit") != std::string::npos);
  CHECK(soft.find("--force") != std::string::npos);
  c.numerics.force = true;
  CHECK(error_of(c).empty());
  c = small_strip();
  c.protocol.target_se = 1.5;
  const auto target = error_of(c);
  CHECK(target.find("target-se") != std::string::npos);
  CHECK(target.find("(0, 1)") != std::string::npos);
  c.protocol.target_se = 0;  // off
  CHECK(error_of(c).empty());
  c = small_strip();
  c.material.rolling_model = "rolling_z";
  CHECK(error_of(c).find("eq16, ai_a, ai_c, none") != std::string::npos);
  // The ShearCell itself validates: nothing is built from bad input.
  c = small_strip();
  c.material.density_kg_m3 = 0;
  CHECK_THROWS_AS(ShearCell(c), rheo::InputError);
}

TEST_CASE("a material file sets parameters and names the file, line and key of a mistake", "[sim][input]") {
  SimulationConfig c;
  apply_material_text("[material]\nmu = 0.35\nrolling-model = \"ai_a\"\n[cell]\nparticles = 1234\n", "m.toml", c);
  CHECK(c.material.friction == 0.35);
  CHECK(c.material.rolling_model == "ai_a");
  CHECK(c.cell.particles == 1234);
  try {
    apply_material_text("[material]\nmu = 0.35\nmue = 0.2\n", "m.toml", c);
    FAIL("no error");
  } catch (const rheo::InputError& e) {
    CHECK(std::string(e.what()).find("m.toml:3") != std::string::npos);
    CHECK(std::string(e.what()).find("material.mue") != std::string::npos);
  }
  CHECK_THROWS_WITH(apply_material_text("[cell]\nparticles = \"many\"\n", "m.toml", c),
                    Catch::Contains("expected an integer"));
  SimulationConfig bundled;
  apply_material_file(std::string(RHEO_SOURCE_DIR) + "/sim/materials/opalinski-2016-table2.toml", bundled);
  CHECK(bundled.material.shear_modulus_Pa == 5.09e9);
  CHECK(bundled.cell.particles == 4000);
}

TEST_CASE("the same seed gives the same run bit for bit, on one thread or two", "[sim][reproducible]") {
  auto run = [](int threads, std::uint64_t seed) {
    auto c = small_strip();
    c.numerics.threads = threads;
    c.numerics.seed = seed;
    ShearCell cell(c);
    cell.settle();
    cell.compact();
    return cell.shear(100);
  };
  const RatePoint a = run(1, 3), b = run(1, 3), c2 = run(2, 3), other = run(1, 4);
  CHECK(a.tau_Pa == b.tau_Pa);
  CHECK(a.sigma_Pa == b.sigma_Pa);
  CHECK(a.solid_fraction == b.solid_fraction);
  CHECK(a.steps == b.steps);
  CHECK(a.tau_Pa == c2.tau_Pa);
  CHECK(a.sigma_Pa == c2.sigma_Pa);
  CHECK(a.tau_Pa != other.tau_Pa);
  // Physically sane: the lid holds its load, the bed is dense, tau/sigma of frictional disks.
  CHECK(a.sigma_Pa == Approx(8000).epsilon(0.05));
  CHECK(a.solid_fraction > 0.7);
  CHECK(a.solid_fraction < 0.86);
  CHECK(a.ratio > 0.15);
  CHECK(a.ratio < 0.5);
}

TEST_CASE("a blow-up stops the run and names the step and the particle", "[sim][blowup]") {
  Material m;
  ContactLaw law = build_contact_law(m);
  Particles p;
  p.add(0, 0, 1e-4, 1550, 1e-4, Role::flow);
  p.add(2.1e-4, 0, 1e-4, 1550, 1e-4, Role::flow);
  p.vx_m_s[1] = -50;  // 50 m/s head-on with a step far too long for it
  DemOptions o;
  o.time_step_s = 1e-7;
  o.skin_m = 1e-5;
  DemSystem dem(std::move(p), Box{0, false}, std::move(law), o);
  try {
    for (int k = 0; k < 100; ++k) dem.step();
    FAIL("no blow-up");
  } catch (const BlowUp& e) {
    CHECK(e.step() >= 1);
    CHECK(e.step() <= 5);  // touches after 2 steps, then 5 um deeper per step: past 5 % of r by step 4
    CHECK(e.particle() == 0);
    CHECK(std::string(e.what()).find("at step " + std::to_string(e.step()) + ", particle 0") != std::string::npos);
    CHECK(std::string(e.what()).find("overlap") != std::string::npos);
  }
  Particles q;
  q.add(0, 0, 1e-4, 1550, 1e-4, Role::flow);
  q.add(1e-3, 0, 1e-4, 1550, 1e-4, Role::flow);
  q.vy_m_s[1] = std::numeric_limits<double>::quiet_NaN();
  DemSystem nan_run(std::move(q), Box{0, false}, build_contact_law(m), o);
  try {
    nan_run.step();
    FAIL("no blow-up");
  } catch (const BlowUp& e) {
    CHECK(e.particle() == 1);
    CHECK(std::string(e.what()).find("not finite") != std::string::npos);
  }
}

TEST_CASE("steady state: ten successive values within 1 %", "[sim][steady]") {
  SteadyStateDetector d(10, 0.01);
  for (int k = 0; k < 9; ++k) CHECK_FALSE(d.add(0.5));
  CHECK(d.add(0.5));
  SteadyStateDetector drifting(10, 0.01);
  bool steady = false;
  for (int k = 0; k < 30; ++k) steady = drifting.add(0.5 + 0.001 * k);  // span of ten = 0.009 / 0.52
  CHECK_FALSE(steady);
  SteadyStateDetector loose(10, 0.02);
  for (int k = 0; k < 30; ++k) steady = loose.add(0.5 + 0.001 * k);
  CHECK(steady);
}

TEST_CASE("shear band of a linear and of a localised profile", "[sim][measure]") {
  std::vector<double> y, v_linear, v_band;
  for (int k = 0; k < 20; ++k) {
    y.push_back((k + 0.5) * 1e-4);
    v_linear.push_back(1.0 * (1 - (k + 0.5) / 20.0));
    v_band.push_back(k < 5 ? 1.0 - (k + 0.5) / 5.0 : 0.0);  // all shear in the lowest 0.5 mm
  }
  const ShearBand linear = shear_band(y, v_linear, 1.0, 1e-4);
  CHECK(linear.width_m == Approx(2e-3).epsilon(1e-9));
  CHECK(linear.bulk_shear_rate_per_s == Approx(500).epsilon(1e-9));
  const ShearBand band = shear_band(y, v_band, 1.0, 1e-4);
  CHECK(band.width_m == Approx(0.5e-3).epsilon(1e-9));
}

TEST_CASE("compare interpolates on log rate and sums up R^2 and RMSE", "[sim][compare]") {
  const std::vector<SimulatedPoint> sim = {{10, 0.30, {}}, {100, 0.40, {}}};
  CHECK(*interpolate_ratio(sim, std::sqrt(10.0 * 100.0)) == Approx(0.35));
  CHECK_FALSE(interpolate_ratio(sim, 5).has_value());
  std::vector<MeasuredPoint> measured(3);
  measured[0].gamma_dot_per_s = 10;
  measured[0].ratio = 0.32;
  measured[1].gamma_dot_per_s = 100;
  measured[1].ratio = 0.38;
  measured[2].gamma_dot_per_s = 1000;  // outside: left out, counted
  measured[2].ratio = 0.5;
  const Comparison c = compare(measured, sim);
  REQUIRE(c.points.size() == 2);
  CHECK(c.outside_range == 1);
  CHECK(c.rmse == Approx(0.02));
  // mean 0.35, SS_tot = 2 * 0.03^2 = 0.0018, SS_res = 2 * 0.02^2 = 0.0008: R^2 = 1 - 0.8/1.8
  CHECK(c.r_squared == Approx(1 - 0.0008 / 0.0018));
  const auto j = nlohmann::json::parse(R"([{"gamma_dot_per_s": 20, "ratio": 0.4, "material": "semolina"}])");
  CHECK(measured_points(j, "m.json").at(0).material == "semolina");
  CHECK_THROWS_WITH(simulated_points(nlohmann::json::parse(R"({"points": [{"ratio": 0.3}]})"), "s.json"),
                    Catch::Contains("points[0].gamma_dot_per_s"));
  // ratio_se is optional: read when present, nullopt when absent or null (an older file).
  const auto with_se = simulated_points(
      nlohmann::json::parse(
          R"({"points": [{"gamma_dot_per_s": 10, "ratio": 0.3, "ratio_se": 0.012}, {"gamma_dot_per_s": 20, "ratio": 0.31},
                     {"gamma_dot_per_s": 30, "ratio": 0.32, "ratio_se": null}]})"),
      "s.json");
  REQUIRE(with_se.size() == 3);
  REQUIRE(with_se[0].ratio_se.has_value());
  CHECK(*with_se[0].ratio_se == 0.012);
  CHECK_FALSE(with_se[1].ratio_se.has_value());
  CHECK_FALSE(with_se[2].ratio_se.has_value());
  CHECK_THROWS_WITH(
      simulated_points(nlohmann::json::parse(R"([{"gamma_dot_per_s": 10, "ratio": 0.3, "ratio_se": -1}])"), "s.json"),
      Catch::Contains("points[0].ratio_se"));
}

TEST_CASE("sim: a point carries finite positive SEs, and a target SE runs a rate longer until it is met",
          "[sim][uncertainty]") {
  // The 160-grain strip at 2 kPa and kappa = 1000, 100 1/s, after a transient of 0.3 strain.
  auto c = small_strip();
  c.cell.normal_stress_Pa = 2000;
  c.numerics.stiffness_scale = stiffness_scale_for_kappa(c.material, 1000, c.cell.normal_stress_Pa);
  c.numerics.seed = 3;
  c.protocol.transient_strain = 0.3;
  c.protocol.max_strain = 5;
  auto run = [](const SimulationConfig& config) {
    ShearCell cell(config);
    cell.settle();
    cell.compact();
    return cell.shear(100);
  };
  const RatePoint plain = run(c);
  INFO("without a target: strain " << plain.strain << ", tau/sigma " << plain.ratio << " +- " << plain.ratio_se
                                   << ", phi " << plain.solid_fraction << " +- " << plain.solid_fraction_se);
  CHECK(plain.steady);
  CHECK(std::isfinite(plain.ratio_se));
  CHECK(plain.ratio_se > 0);
  CHECK(plain.ratio_se < 0.5 * plain.ratio);
  CHECK(std::isfinite(plain.solid_fraction_se));
  CHECK(plain.solid_fraction_se > 0);
  CHECK(plain.solid_fraction_se < 0.05 * plain.solid_fraction);
  CHECK(plain.independent_blocks >= 16);
  CHECK(plain.solid_fraction_blocks >= 16);
  CHECK_FALSE(plain.target_se_met);
  // The blocking curve is there and its first level is the naive SE of the bins (below the chosen).
  REQUIRE(plain.ratio_se_by_block.size() >= 5);
  CHECK(plain.ratio_se_by_block.front() < plain.ratio_se);

  c.protocol.target_se = 0.05;
  const RatePoint targeted = run(c);
  INFO("with a 5 % target: strain " << targeted.strain << ", tau/sigma " << targeted.ratio << " +- "
                                    << targeted.ratio_se << " (" << targeted.independent_blocks << " blocks)");
  CHECK(targeted.strain > 1.5 * plain.strain);
  if (targeted.target_se_met) {
    CHECK(targeted.se_plateau);
    CHECK(targeted.ratio_se < 0.05 * targeted.ratio);
    CHECK(targeted.strain < c.protocol.max_strain);
  } else {
    CHECK(targeted.strain >= c.protocol.max_strain * 0.999);
  }
  // On this seed it is met (4.6 % at strain 3.8, 16 Dec 2026): a change that never meets it fails.
  CHECK(targeted.target_se_met);
  // The same bed up to the first stop: the longer run starts as the plain one did.
  CHECK(targeted.steps > plain.steps);
  const auto j = point_json(targeted);
  CHECK(j["ratio_se"].get<double>() == targeted.ratio_se);
  CHECK(j["target_se_met"] == true);
  CHECK(j["target_se"] == 0.05);
  CHECK_FALSE(point_json(plain).contains("target_se_met"));
}
