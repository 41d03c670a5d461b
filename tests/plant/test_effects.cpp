// The dry run's concealed effects (plant/effect_registry.hpp, plant/effects/): the registry's
// parsing and its errors, every effect's parameters inside their ranges, and each mechanism in the
// plant against a hand-computed value or an exact solution.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <string>

#include "core/error.hpp"
#include "plant/effect_registry.hpp"
#include "plant/rig_plant.hpp"
#include "profile/rig_profile.hpp"
#include "reduction/equations.hpp"

using namespace rheo;

namespace {

const profile::RigProfile& rig() {
  static const auto r =
      profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
  return r;
}

std::string error_of(const std::string& text) {
  try {
    plant::parse_effect_spec(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A plant with the plate on the bed, no transducer noise, the nominal bed and one effect (or none).
plant::RigPlant plant_with(const std::string& effect) {
  std::vector<plant::EffectSpec> effects;
  if (!effect.empty()) effects.push_back(plant::parse_effect_spec(effect));
  plant::RigPlant p(rig(), plant::PowderModel{}, plant::SealFriction{}, plant::TransducerNoise{0, 0, 0}, 3, 4.0,
                    plant::FillScatter{0, 1, 0}, effects);
  p.lower_plate();
  return p;
}

// Runs the plant at a constant speed for `seconds` in steps of 20 ms (the amplifier's 50 Hz).
void run_at(plant::RigPlant& p, double rpm, double seconds) {
  const double start = p.time_s();
  for (int k = 1; k <= static_cast<int>(seconds * 50); ++k) p.advance(start + k * 0.02, rpm);
}

// F_t of the plant's nominal bed at a speed with τ/σ replaced by `ratio` (+ a seal extra).
double Ft_at_ratio(double rpm, double ratio, double seal_extra_N = 0) {
  const auto s = plant::steady_truth(rig(), plant::PowderModel{}, plant::SealFriction{}, rpm);
  return plant::Ft_for_tau(rig().geometry, ratio * s.sigma_Pa) + s.tare_Ft_N + seal_extra_N;
}

}  // namespace

TEST_CASE("an effect spec takes every parameter's default and the values given") {
  const auto spec = plant::parse_effect_spec("seal_friction:load_N_per_kPa=0.01, stribeck_rpm=60");
  CHECK(spec.id == "seal_friction");
  CHECK(spec.values.at("load_N_per_kPa") == 0.01);
  CHECK(spec.values.at("stribeck_rpm") == 60);
  CHECK(spec.values.at("stribeck_ratio") == 3);  // the default
  CHECK(plant::parse_effect_spec("motor_slip").values.at("slip_factor") == 2.5);
}

TEST_CASE("a bad effect spec is refused naming the option, the id, the parameter and the range") {
  const auto unknown = error_of("moisture_gain");
  CHECK(unknown.find("--effect") != std::string::npos);
  CHECK(unknown.find("unknown effect id 'moisture_gain'") != std::string::npos);
  CHECK(unknown.find("motor_slip") != std::string::npos);  // the known ids are listed
  const auto name = error_of("motor_slip:slip=2");
  CHECK(name.find("motor_slip: unknown parameter 'slip'") != std::string::npos);
  CHECK(name.find("slip_factor (1.05 to 3)") != std::string::npos);
  const auto range = error_of("wall_slip:wall_friction=2");
  CHECK(range.find("wall_slip: wall_friction = 2 is outside its physical range 0.05 to 1.2") != std::string::npos);
  CHECK(error_of("wall_slip:wall_friction=0.3x").find("must be a number") != std::string::npos);
  CHECK(error_of("wall_slip:wall_friction").find("expected name=value") != std::string::npos);
  CHECK(error_of("").find("expected ID") != std::string::npos);
}

TEST_CASE("every effect is a catalogue id with parameters whose defaults lie in their ranges") {
  const std::set<std::string> catalogue = {"capillary_cohesion",
                                           "bridge_lubrication",
                                           "rate_dependent_friction",
                                           "rolling_resistance",
                                           "grain_softening",
                                           "inertial_rheology",
                                           "cohesive_rheology",
                                           "shear_localisation",
                                           "dilatancy",
                                           "motor_slip",
                                           "seal_friction",
                                           "wall_slip",
                                           "radial_rate_variation",
                                           "load_cell_drift",
                                           "centrifugal_vibration",
                                           "moisture_loss",
                                           "frictional_heating"};
  std::set<std::string> seen;
  REQUIRE(plant::effect_types().size() >= 10);
  for (const auto& t : plant::effect_types()) {
    INFO(t.id);
    CHECK(catalogue.contains(t.id));
    CHECK(seen.insert(t.id).second);
    CHECK(!t.summary.empty());
    CHECK(!t.parameters.empty());
    for (const auto& p : t.parameters) {
      INFO(p.name);
      CHECK(p.min < p.max);
      CHECK(p.default_value >= p.min);
      CHECK(p.default_value <= p.max);
      CHECK(!p.meaning.empty());
    }
    CHECK(plant::make_effect(plant::parse_effect_spec(t.id)) != nullptr);
    CHECK(plant::describe_effects().find(t.id + " (" + t.entry + ")") != std::string::npos);
  }
}

TEST_CASE("without an effect the plant's steady state is the bed model's") {
  auto p = plant_with("");
  run_at(p, 100, 80);
  CHECK(p.state().Ft_N == Approx(plant::steady_truth(rig(), {}, {}, 100).Ft_N).epsilon(1e-6));
  CHECK(p.motor_slip_factor() == 1);
}

TEST_CASE("a shear band makes the bed answer at the rate γ̇ δ / w_b") {
  auto p = plant_with("shear_localisation:band_width_mm=1.5");
  run_at(p, 40, 80);
  const auto s = plant::steady_truth(rig(), {}, {}, 40);
  const double ratio = plant::bed_ratio(plant::PowderModel{}, s.gamma_dot_per_s * s.bed_height_mm / 1.5, s.sigma_Pa);
  CHECK(ratio > s.ratio + 0.005);  // μ(I) rises with the rate: the band shows
  CHECK(p.state().Ft_N == Approx(Ft_at_ratio(40, ratio)).epsilon(1e-6));
}

TEST_CASE("capillary cohesion adds Willett bridges summed by Rumpf: 624 Pa at 14 % with every contact wet") {
  // Hand-computed: X = 14/86 = 0.1628 dry basis, 0.0448 above the monolayer; V_b = 2 V_p 1.45 0.0448 / 5
  // = 3.673e-13 m³; ŝ = 2.5 µm √(150 µm / V_b) = 0.0505; F = 2π 150 µm 0.072 cos 40° / 1.1316 = 4.594e-5 N;
  // c = (0.55/0.45) F / d² = 623.8 Pa.
  auto p = plant_with("capillary_cohesion:wet_contact_share=1,formation_time_s=1e-6");
  run_at(p, 20, 80);
  const auto s = plant::steady_truth(rig(), {}, {}, 20);
  CHECK(p.state().Ft_N == Approx(Ft_at_ratio(20, s.ratio + 623.8 / s.sigma_Pa)).epsilon(2e-4));
}

TEST_CASE("the seal's load part acts only with the plate on, its Stribeck part in the tare too") {
  auto p = plant_with("seal_friction:load_N_per_kPa=0.02,stribeck_ratio=3,stribeck_rpm=40,stribeck_N=0.1");
  run_at(p, 40, 80);
  const auto s = plant::steady_truth(rig(), {}, {}, 40);
  const double e = std::exp(-1.0);  // at n = v_S
  CHECK(p.state().Ft_N ==
        Approx(Ft_at_ratio(40, s.ratio, 0.1 * e + 0.02 * s.sigma_Pa / 1000 * (1 + 2 * e))).epsilon(1e-6));
  p.lift_plate();
  run_at(p, 40, 80);
  CHECK(p.state().Ft_N == Approx(s.tare_Ft_N + 0.1 * e).epsilon(1e-6));
}

TEST_CASE("wall slip caps τ/σ at the sandpaper's friction") {
  auto p = plant_with("wall_slip:wall_friction=0.3,clog_rise=0");
  run_at(p, 100, 80);
  const auto s = plant::steady_truth(rig(), {}, {}, 100);
  REQUIRE(s.ratio > 0.5);
  // The soft minimum 0.5 (r + cap − √((r − cap)² + 0.01²)) is within 0.0001 of the cap here.
  const double capped = 0.5 * (s.ratio + 0.3 - std::sqrt((s.ratio - 0.3) * (s.ratio - 0.3) + 1e-4));
  CHECK(capped == Approx(0.3).margin(1e-4));
  CHECK(p.state().Ft_N == Approx(Ft_at_ratio(100, capped)).epsilon(1e-6));
}

TEST_CASE("vibration weakens the bed by its fraction at 300 rpm, as n²") {
  auto p = plant_with("centrifugal_vibration:weakening_at_300rpm=0.04");
  run_at(p, 150, 80);
  const auto s = plant::steady_truth(rig(), {}, {}, 150);
  CHECK(p.state().Ft_N == Approx(Ft_at_ratio(150, s.ratio * (1 - 0.04 * 0.25))).epsilon(1e-6));
}

TEST_CASE("the load cells drift by the stated trend when the walk is off") {
  auto p = plant_with("load_cell_drift:trend_N_per_h=0.2,walk_N_per_sqrt_h=0,normal_share=0.5");
  run_at(p, 0, 1800);
  const auto noisy = p.read(1);
  CHECK(noisy.Ft_N - p.state().Ft_N == Approx(0.1).epsilon(1e-6));
  CHECK(noisy.Fn_N - p.state().Fn_N == Approx(0.05).epsilon(1e-6));
}

TEST_CASE("the random walk of a drift grows as √t over many seeds") {
  // Over 40 seeds the SD of the offset after 1 h is walk_N_per_sqrt_h (0.1 N), within its sampling error.
  double ss = 0;
  const int seeds = 40;
  for (int seed = 1; seed <= seeds; ++seed) {
    plant::RigPlant p(rig(), {}, {}, plant::TransducerNoise{0, 0, 0}, static_cast<std::uint64_t>(seed), 4.0, {0, 1, 0},
                      {plant::parse_effect_spec("load_cell_drift:trend_N_per_h=0,walk_N_per_sqrt_h=0.1")});
    for (int k = 1; k <= 3600; ++k) p.advance(k * 1.0, 0);
    const double offset = p.read(1).Ft_N - p.state().Ft_N;
    ss += offset * offset;
  }
  CHECK(std::sqrt(ss / seeds) == Approx(0.1).epsilon(0.3));
}

TEST_CASE("the bed heats to T_amb + P/h under the shear power, and τ/σ falls with T") {
  auto p = plant_with("frictional_heating:dratio_dT_per_K=0.002");
  run_at(p, 300, 6000);  // 12 time constants C/h = 500 s
  const double T = p.temperature_C();
  const auto s = plant::steady_truth(rig(), {}, {}, 300);
  const double ratio = s.ratio - 0.002 * (T - 22);
  const double power_W =
      ratio * s.sigma_Pa * reduction::annulus_area_m2(rig().geometry) * std::numbers::pi * 0.095 * 300 / 60;
  CHECK(T == Approx(22 + power_W / 0.5).epsilon(1e-4));
  CHECK(T > 40);
  CHECK(p.state().Ft_N == Approx(Ft_at_ratio(300, ratio)).epsilon(1e-4));
}

TEST_CASE("a bed at rest dries as Lewis's law and τ/σ follows its moisture") {
  auto p = plant_with("moisture_loss:drying_rate_per_s=1e-4,equilibrium_pct=9,ratio_per_pct=0.012");
  p.lift_plate();  // no shear: no heating, drying at the ambient's rate
  run_at(p, 0, 3000);
  const double X = 9 + 5 * std::exp(-1e-4 * 3000);  // X_e + (X_0 − X_e) e^{−kt}
  CHECK(p.moisture_pct() == Approx(X).epsilon(1e-3));
  p.lower_plate();
  run_at(p, 20, 80);  // heating over 80 s at 20 rpm is far below a kelvin
  const auto s = plant::steady_truth(rig(), {}, {}, 20);
  CHECK(p.state().Ft_N == Approx(Ft_at_ratio(20, s.ratio + 0.012 * (p.moisture_pct() - 14))).epsilon(1e-3));
}

TEST_CASE("softening drops the contacts' friction as T passes Gordon–Taylor's Tg(X)") {
  // Tg at 14 %: (0.86 · 410 + 4.3 · 0.14 · 136)/(0.86 + 4.3 · 0.14) − 273.15 = 434.47/1.462 − 273.15 = 24.0 °C; at 22
  // °C the Fermi share is 1/(1 + e^{(24.0 − 22)/8}) = 0.437.
  auto p = plant_with("grain_softening:friction_drop=0.1,width_K=8,bulk_per_contact=0.5");
  run_at(p, 5, 60);
  const auto s = plant::steady_truth(rig(), {}, {}, 5);
  const double Tg = (0.86 * 410 + 4.3 * 0.14 * 136) / (0.86 + 4.3 * 0.14) - 273.15;
  const double share = 1 / (1 + std::exp((Tg - p.temperature_C()) / 8));
  CHECK(Tg == Approx(24.03).margin(0.01));
  CHECK(share == Approx(0.437).margin(0.002));
  CHECK(p.state().Ft_N == Approx(Ft_at_ratio(5, s.ratio - 0.05 * share)).epsilon(1e-4));
}

TEST_CASE("rate-dependent friction loses half its drop at the transition speed") {
  // v = c_v γ̇ d = v_c: pick the speed at which γ̇ = v_c / (c_v d).
  auto p = plant_with("rate_dependent_friction:friction_drop=0.2,transition_speed_m_s=0.01,slip_speed_factor=0.3");
  const double gamma_dot = 0.01 / (0.3 * 0.3e-3);
  const auto s0 = plant::steady_truth(rig(), {}, {}, 60);
  const double rpm = 60 * gamma_dot / s0.gamma_dot_per_s;  // γ̇ ∝ n (dilation aside: checked below)
  run_at(p, rpm, 80);
  const auto s = plant::steady_truth(rig(), {}, {}, rpm);
  const double x = std::pow(s.gamma_dot_per_s / gamma_dot, 3);
  CHECK(x == Approx(1).epsilon(0.01));
  CHECK(p.state().Ft_N == Approx(Ft_at_ratio(rpm, s.ratio - 0.5 * 0.2 * x / (1 + x))).epsilon(1e-6));
}

TEST_CASE("motor slip reaches the drive as a factor on its true slip") {
  CHECK(plant_with("motor_slip:slip_factor=2").motor_slip_factor() == 2);
}
