// The contact law's parts one by one against hand-computed values, and the extension seam.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "sim/contact_parts.hpp"
#include "sim/contact_registry.hpp"
#include "sim/dem_system.hpp"

using namespace rheo::sim;
using Catch::Detail::Approx;

TEST_CASE("Mindlin stiffness 8 G* a equals PFC's k_s with R~ = 2 R*", "[sim][contact]") {
  const double G = 5.09e9, nu = 0.2, r_eff = 4.5e-5, overlap = 2.0e-7;
  const ElasticPair e = elastic_pair(G, nu);
  const double a = std::sqrt(r_eff * overlap);
  const double fn = 4.0 / 3.0 * e.youngs_eff_Pa * a * overlap;
  // PFC manual (Hertz-Mindlin): k_s = 2 (3 G^2 (1 - nu) R~ |F_n|)^{1/3} / (2 - nu), R~ = 2 R*.
  const double k_pfc = 2 * std::cbrt(3 * G * G * (1 - nu) * 2 * r_eff * fn) / (2 - nu);
  CHECK(8 * e.shear_eff_Pa * a == Approx(k_pfc).epsilon(1e-12));
  // PFC's normal law with R~: F = 2 G sqrt(2 R~) / (3 (1 - nu)) U^{3/2}, the same Hertz force.
  CHECK(2 * G * std::sqrt(2 * 2 * r_eff) / (3 * (1 - nu)) * std::pow(overlap, 1.5) == Approx(fn).epsilon(1e-12));
}

TEST_CASE("Hertz part gives 4/3 E* sqrt(R*) d^{3/2}, not the printed sqrt(d)", "[sim][contact]") {
  HertzNormal hertz(elastic_pair(1e9, 0.25));  // E* = G/(1-nu) = 1.3333e9
  ContactGeometry g;
  g.overlap_m = 1e-6;
  g.radius_eff_m = 1e-3;
  ContactHistory h;
  ContactForce f;
  hertz.apply(g, h, f);
  // 4/3 * 1.33333e9 * 0.0316228 * 1e-9 = 0.0562183 N
  CHECK(f.normal_N == Approx(4.0 / 3.0 * (1e9 / 0.75) * std::sqrt(1e-3) * 1e-9).epsilon(1e-12));
  CHECK(f.normal_N == Approx(0.0562183).epsilon(1e-5));
  CHECK(f.normal_stiffness_N_m == Approx(1.5 * f.normal_N / g.overlap_m).epsilon(1e-12));
}

TEST_CASE("Tsuji alpha vanishes at e = 1 and matches LAMMPS's polynomial", "[sim][contact]") {
  CHECK(std::abs(TsujiDamping::alpha_of_restitution(1.0)) < 1e-3);
  CHECK(TsujiDamping::alpha_of_restitution(0.5) == Approx(0.340740625).epsilon(1e-9));
  TsujiDamping tsuji(elastic_pair(1e9, 0.25), 0.5);
  CHECK(tsuji.alpha() == Approx(std::sqrt(2.0) * 0.340740625).epsilon(1e-9));
}

TEST_CASE("Coulomb cuts the tangential spring to mu |F_n| and keeps it there", "[sim][contact]") {
  CoulombFriction coulomb(0.3);
  ContactGeometry g;
  g.overlap_m = 1e-7;
  ContactHistory h;
  h.tangential_force_N = -5.0;
  ContactForce f;
  f.normal_N = 10.0;
  f.tangential_N = -5.0;
  coulomb.apply(g, h, f);
  CHECK(f.tangential_N == Approx(-3.0));
  CHECK(h.tangential_force_N == Approx(-3.0));
  CHECK(f.sliding);
}

TEST_CASE("rolling type A opposes the relative spin with mu_r R* |F_n|", "[sim][contact]") {
  RollingConstantTorque rolling(0.1);
  ContactGeometry g;
  g.overlap_m = 1e-7;
  g.radius_eff_m = 2e-3;
  g.relative_spin_rad_s = -4.0;
  ContactHistory h;
  ContactForce f;
  f.normal_N = 3.0;
  rolling.apply(g, h, f);
  CHECK(f.rolling_moment_Nm == Approx(0.1 * 2e-3 * 3.0));
}

TEST_CASE("the law runs parts stage by stage and names the part that limits the step", "[sim][contact]") {
  Material m;
  m.rolling_model = "ai_c";
  ContactLaw law = build_contact_law(m);
  const auto names = law.part_names();
  REQUIRE(names == std::vector<std::string>{"hertz", "tsuji", "mindlin", "coulomb", "rolling_c"});
  ContactScale s;
  s.mass_eff_min_kg = 1e-9;
  s.radius_eff_max_m = 5e-5;
  s.rolling_inertia_min_kgm2 = 1e-17;
  s.force_max_N = 1e-3;
  std::string limiting;
  const double dt = law.critical_time_step_s(s, &limiting);
  // The tangential oscillation (m_t = m*/3, k_t = 8 G* a ~ 0.89 k_n) is faster than the normal one.
  CHECK(limiting == "mindlin");
  const double hertz_dt = law.find("hertz")->critical_time_step_s(s);
  CHECK(dt < hertz_dt);
  CHECK(dt == Approx(hertz_dt * std::sqrt(2 * m.shear_modulus_Pa / (1 - m.poisson) / 3 /
                                          (8 * m.shear_modulus_Pa / (2 * (2 - m.poisson)))))
                  .epsilon(1e-9));
}

TEST_CASE("an unknown part name is an error listing the known ones", "[sim][contact]") {
  Material m;
  m.extra_parts = {"capillary_bridge"};
  try {
    build_contact_law(m);
    FAIL("no error");
  } catch (const rheo::InputError& e) {
    CHECK(std::string(e.what()).find("unknown contact part 'capillary_bridge'") != std::string::npos);
    CHECK(std::string(e.what()).find("hertz") != std::string::npos);
  }
}

namespace {
// A test extension with a range: a constant attraction while the gap is below 10 um, standing in
// for a capillary bridge. It is registered by name and reaches the step loop untouched.
class TestBridge final : public ContactPart {
 public:
  std::string name() const override { return "test_bridge"; }
  ContactStage stage() const override { return ContactStage::normal_elastic; }
  void apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const override {
    if (c.overlap_m > -10e-6) {
      f.normal_N -= 1e-3;
      h.extra[static_cast<std::size_t>(slot_)] += 1;  // counts the steps the bridge held
    }
  }
  double range_m(double) const override { return 10e-6; }
  int history_slots() const override { return 1; }
  void assign_history_slot(int first) override { slot_ = first; }

 private:
  int slot_ = -1;
};
}  // namespace

TEST_CASE("a new part with a range plugs in by name and acts across a gap", "[sim][contact]") {
  register_contact_part("test_bridge", [](const Material&) { return std::make_unique<TestBridge>(); });
  Material m;
  m.extra_parts = {"test_bridge"};
  ContactLaw law = build_contact_law(m);
  Particles p;
  p.add(0, 0, 1e-4, 1000, 1e-4, Role::flow);
  p.add(2e-4 + 5e-6, 0, 1e-4, 1000, 1e-4, Role::flow);  // 5 um gap: inside the bridge's range
  DemOptions o;
  o.time_step_s = 1e-9;
  o.skin_m = 1e-6;
  DemSystem dem(std::move(p), Box{0, false}, std::move(law), o);
  dem.step();
  // Attraction: particle 0 (left) is pulled towards +x, particle 1 towards -x.
  CHECK(dem.particles().fx_N[0] == Approx(1e-3));
  CHECK(dem.particles().fx_N[1] == Approx(-1e-3));
  REQUIRE(dem.pairs().size() == 1);
  CHECK(dem.history(0).extra[0] == Approx(2.0));  // the initial force evaluation and one step
}
