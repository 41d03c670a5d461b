// The diagnosis on force logs made by the proof's generator (prove/recording.cpp: its own torque
// integral, noise, fills, tares and calibration offset), not by the candidates' forward models.
// Catalogue C14: radial variation of the rate "blurs sharp features over ±7 %; otherwise
// negligible". So it can be named only where the simulated curve has a sharp feature, and there it
// must be: a curve whose τ/σ falls by 0.1 between 99 and 101 1/s (made for this test), visited
// densely around the step at one bed height.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"
#include "profile/rig_profile.hpp"
#include "prove/recording.hpp"
#include "reduction/visits.hpp"

using namespace rheo;

namespace {

prove::BedCurve step_curve() {
  prove::BedCurve c;
  c.source = "step test curve";
  c.sigma_Pa = 7578;  // the plate alone: the recorded σ, so no rate mapping
  c.points = {{1, 0.52, 0.80},   {30, 0.51, 0.80},  {99, 0.50, 0.80},
              {101, 0.40, 0.80}, {300, 0.39, 0.80}, {1000, 0.38, 0.80}};
  return c;
}

diagnose::SimulatedCurve as_simulated(const prove::BedCurve& c) {
  diagnose::SimulatedCurve s;
  s.source = c.source;
  s.sigma_Pa = c.sigma_Pa;
  s.particle_d_mm = 0.30;
  s.particle_density_kg_m3 = 1450;
  for (const auto& p : c.points) s.points.push_back({p.gamma_dot_per_s, p.ratio, 0, p.solid_fraction});
  return s;
}

// At δ = 3 mm, γ̇ = π D_m n / δ ≈ 1.66 n: the step sits at 60 rpm; ±7 % in rate is 56-64 rpm.
prove::LogDesign around_the_step() {
  prove::LogDesign d;
  d.speeds_rpm = {10, 30, 48, 54, 57, 59, 61, 63, 66, 72, 120, 200};
  d.tare_speeds_rpm = d.speeds_rpm;
  d.repetitions = 2;
  return d;
}

// Logs recorded by prove::record_log, one per design (each with its own seed), diagnosed blind
// against `curve` as the simulation.
diagnose::Diagnosis diagnose_generated(const prove::Hidden& hidden, std::uint64_t seed, const prove::BedCurve& curve,
                                       const std::vector<prove::LogDesign>& designs) {
  const auto rig = profile::load_profile(std::string(RHEO_SOURCE_DIR) + "/hw-profiles/opalinski-2016.toml");
  // A calibration the diagnosis must absorb (level and scale), not name.
  const prove::Calibration calibration{0.03, 1.08};
  std::vector<forcelog::ForceLog> logs;
  for (std::size_t k = 0; k < designs.size(); ++k) {
    auto recorded = prove::record_log(designs[k], hidden, calibration, curve, rig, seed * 10 + k);
    recorded.log.source = "generated-" + std::to_string(seed) + "-" + std::to_string(k) + ".csv";
    logs.push_back(std::move(recorded.log));
  }
  diagnose::DiagnosisInput in;
  in.rigs.assign(logs.size(), rig);
  reduction::ReduceOptions options;
  options.skip_unsteady = true;
  in.visits = reduction::reduce_visits(logs, in.rigs, options);
  in.curves = {as_simulated(curve)};
  for (const auto& log : logs) in.log_sources.push_back(log.source);
  in.seed = seed;
  return diagnose::diagnose(in);
}

diagnose::Diagnosis diagnose_generated(const prove::Hidden& hidden, std::uint64_t seed) {
  return diagnose_generated(hidden, seed, step_curve(), {around_the_step(), around_the_step()});
}

// A μ(I)-like curve at 8 kPa (made for these tests), its φ falling by `phi_per_I` times I.
prove::BedCurve mu_of_I_curve(double phi_per_I) {
  prove::BedCurve curve;
  curve.source = "mu(I) test curve";
  curve.sigma_Pa = 8000;
  for (double g = 1; g <= 1000 * 1.0001; g *= std::sqrt(10.0)) {
    const double I = g * 0.30e-3 * std::sqrt(1450 / 8000.0);
    curve.points.push_back({g, 0.30 + 0.2 * I / (I + 0.05), 0.80 - phi_per_I * I});
  }
  return curve;
}

// A log of 8 speeds up, a tare at each, two fills, at a load on the plate and a bed height.
prove::LogDesign log_at(double height_mm, double load_N) {
  prove::LogDesign d;
  d.speeds_rpm = {5, 10, 20, 40, 75, 125, 200, 300};
  d.tare_speeds_rpm = d.speeds_rpm;
  d.repetitions = 2;
  d.bed_height_mm = height_mm;
  d.added_load_N = load_N;
  return d;
}

bool names_first(const diagnose::Diagnosis& d, const std::string& id) {
  return (d.verdict == "effect" || d.verdict == "unidentifiable") && !d.effects.empty() && d.effects.front() == id;
}

}  // namespace

TEST_CASE(
    "radial variation made by the proof's generator is named where the curve has a sharp step, and the same "
    "logs without it give none",
    "[diagnose][effects]") {
  int named = 0, cases = 0;
  for (double taper_mm : {0.0, 0.3}) {
    for (std::uint64_t seed : {3u, 4u, 5u}) {
      prove::Hidden with;
      with.effect = "radial_rate_variation";
      with.taper_mm = taper_mm;
      const auto d = diagnose_generated(with, seed);
      std::printf("radial taper %.1f mm seed %llu: %s [%s]\n", taper_mm, static_cast<unsigned long long>(seed),
                  d.verdict.c_str(), d.effects.empty() ? "" : d.effects.front().c_str());
      INFO("taper " << taper_mm << " mm, seed " << seed << ": " << d.text);
      // Never another effect first: the smear is not a rate shift (shear band, slip) nor a new law.
      CHECK((d.verdict == "none" || names_first(d, "radial_rate_variation")));
      named += names_first(d, "radial_rate_variation");
      ++cases;
      const auto null = diagnose_generated(prove::Hidden{}, seed);
      INFO("without it: " << null.text);
      CHECK(null.verdict == "none");
    }
  }
  std::printf("radial variation named in %d of %d\n", named, cases);
  CHECK(named >= cases - 1);
}

TEST_CASE("a shear band on the same step moves the step instead of blurring it and is not called radial variation",
          "[diagnose][effects]") {
  // γ̇_true = γ̇ δ/w_b (catalogue B9): the step shifts to a lower nominal speed, sharp as it was.
  for (std::uint64_t seed : {3u, 4u}) {
    prove::Hidden band;
    band.effect = "shear_localisation";
    band.band_width_mm = 2.7;
    const auto d = diagnose_generated(band, seed);
    std::printf("band 2.7 mm seed %llu: %s [%s]\n", static_cast<unsigned long long>(seed), d.verdict.c_str(),
                d.effects.empty() ? "" : d.effects.front().c_str());
    INFO("seed " << seed << ": " << d.text);
    CHECK(d.verdict != "none");
    CHECK(std::find(d.effects.begin(), d.effects.end(), "radial_rate_variation") == d.effects.end());
  }
}

TEST_CASE(
    "dilatancy made by the proof's generator is named from the bed height in a normal-stress series, and the "
    "same logs without it give none",
    "[diagnose][effects]") {
  // A μ(I)-like curve whose φ falls a little with the rate (made for this test, at 8 kPa); the
  // generator's bed loses a further Δφ = k I of packing (catalogue B10), δ ∝ 1/φ, with its LVDT
  // transients; logs at 0, 10 and 30 N on the plate.
  const prove::BedCurve curve = mu_of_I_curve(0.05);
  const std::vector<prove::LogDesign> series = {log_at(3, 0), log_at(3, 10), log_at(3, 30)};
  int named = 0;
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    prove::Hidden with;
    with.effect = "dilatancy";
    with.dphi_dI = 0.3;
    const auto d = diagnose_generated(with, seed, curve, series);
    std::printf("dilatancy 0.3 seed %llu: %s [%s]\n", static_cast<unsigned long long>(seed), d.verdict.c_str(),
                d.effects.empty() ? "" : d.effects.front().c_str());
    INFO("seed " << seed << ": " << d.text);
    CHECK((d.verdict == "none" || names_first(d, "dilatancy")));
    named += names_first(d, "dilatancy");
    const auto null = diagnose_generated(prove::Hidden{}, seed, curve, series);
    INFO("without it: " << null.text);
    CHECK(null.verdict == "none");
  }
  CHECK(named >= 2);
}

TEST_CASE(
    "rate-dependent friction made by the proof's generator is told from a loaded seal at two bed heights, not at "
    "one",
    "[diagnose][effects]") {
  // The generator's contact friction falls with the slip speed v = c_v γ̇ d (catalogue A3); the
  // diagnosis also knows a seal whose lifted-plate tare misses a load part k σ (1 + 2 e^{−(n/n_S)²})
  // (C12). In τ/σ both are σ-free steps, one in γ̇, one in n: at one bed height n ∝ γ̇ and no σ
  // series parts them; a second bed height does.
  const prove::BedCurve curve = mu_of_I_curve(0);
  const std::vector<prove::LogDesign> one_height = {log_at(3, 0), log_at(3, 30)};
  const std::vector<prove::LogDesign> two_heights = {log_at(3, 0), log_at(3, 30), log_at(5, 0), log_at(5, 30)};
  int named = 0, told_apart_at_one_height = 0;
  for (std::uint64_t seed : {7u, 8u, 9u}) {
    prove::Hidden with;
    with.effect = "rate_dependent_friction";
    with.friction_drop = 0.1;
    const auto two = diagnose_generated(with, seed, curve, two_heights);
    const auto one = diagnose_generated(with, seed, curve, one_height);
    std::printf("rate friction 0.1 seed %llu: two heights %s [%s], one height %s [%zu named]\n",
                static_cast<unsigned long long>(seed), two.verdict.c_str(),
                two.effects.empty() ? "" : two.effects.front().c_str(), one.verdict.c_str(), one.effects.size());
    INFO("seed " << seed << ", two heights: " << two.text);
    INFO("one height: " << one.text);
    named += two.verdict == "effect" && two.effects.front() == "rate_dependent_friction";
    // At one height a named effect would be a guess between the two.
    told_apart_at_one_height += one.verdict == "effect";
    const auto null = diagnose_generated(prove::Hidden{}, seed, curve, two_heights);
    CHECK(null.verdict == "none");
  }
  CHECK(named == 3);
  CHECK(told_apart_at_one_height == 0);
}

TEST_CASE(
    "motor slip made by the proof's generator is named by the cell speed it misreads even where its τ/σ footprint is "
    "below the repeatability floor, and the same logs without it give none",
    "[diagnose][effects]") {
  // The generator's rotor lags by slip_rpm_per_N · F_t (catalogue C11), with the inverter current
  // recorded. On a curve rising 0.05 in τ/σ per decade of rate (made for this test) a lag of a few
  // per cent moves τ/σ by about 0.001, under the repeatability floor, but it moves every rate the
  // lab reports beyond the 0.5-1 % a compensated drive holds.
  prove::BedCurve curve;
  curve.source = "log-linear test curve";
  curve.sigma_Pa = 8000;
  for (double g = 1; g <= 1000 * 1.0001; g *= std::sqrt(10.0))
    curve.points.push_back({g, 0.30 + 0.05 * std::log10(g), 0.80});
  auto with_current = [](prove::LogDesign d) {
    d.current_channel = true;
    return d;
  };
  const std::vector<prove::LogDesign> series = {with_current(log_at(3, 0)), with_current(log_at(3, 30))};
  int named = 0, named_below_ratio_floor = 0;
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    prove::Hidden with;
    with.effect = "motor_slip";
    with.slip_rpm_per_N = 0.25;
    const auto d = diagnose_generated(with, seed, curve, series);
    const auto slip = std::find_if(d.candidates.begin(), d.candidates.end(),
                                   [](const diagnose::CandidateResult& c) { return c.id == "motor_slip"; });
    REQUIRE(slip != d.candidates.end());
    std::printf("motor slip 0.25 rpm/N seed %llu: %s [%s], ΔBIC %.1f, τ/σ footprint %.4f, speed %.3f\n",
                static_cast<unsigned long long>(seed), d.verdict.c_str(),
                d.effects.empty() ? "" : d.effects.front().c_str(), slip->delta_bic, slip->footprint,
                slip->speed_footprint);
    INFO("seed " << seed << ": " << d.text);
    CHECK((d.verdict == "none" || names_first(d, "motor_slip")));
    if (names_first(d, "motor_slip")) {
      ++named;
      CHECK(slip->speed_footprint >= 0.01);
      named_below_ratio_floor += slip->footprint < 0.002;
    }
    const auto null = diagnose_generated(prove::Hidden{}, seed, curve, series);
    INFO("without it: " << null.text);
    CHECK(null.verdict == "none");
  }
  CHECK(named >= 2);
  CHECK(named_below_ratio_floor >= 1);  // the speed, not τ/σ, made it material
}

TEST_CASE(
    "a slipping drive made by the proof's generator shows in the bed height where the packing follows the rate, "
    "and the same logs without it give none",
    "[diagnose][effects]") {
  // The rotor lags by slip_rpm_per_N · F_t (C11) and the bed packs as it does at the rate it really
  // turns at (B10): on a curve whose φ falls 0.05 per decade of rate (made for this test) a slip
  // too small to move τ/σ beyond its scatter lowers the bed at the fast speeds. The same slip on
  // a curve of constant φ leaves the heights alone, and there must be less to see.
  const auto curve_with_phi = [](double phi_per_decade) {
    prove::BedCurve curve;
    curve.source = "log-linear test curve";
    curve.sigma_Pa = 8000;
    for (double g = 1; g <= 1000 * 1.0001; g *= std::sqrt(10.0))
      curve.points.push_back({g, 0.30 + 0.01 * std::log10(g), 0.80 - phi_per_decade * std::log10(g)});
    return curve;
  };
  auto with_current = [](prove::LogDesign d) {
    d.current_channel = true;
    return d;
  };
  const std::vector<prove::LogDesign> series = {with_current(log_at(3, 0)), with_current(log_at(3, 30))};
  int named = 0, named_on_flat_packing = 0;
  double evidence_dilatant = 0, evidence_flat = 0;
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    prove::Hidden with;
    with.effect = "motor_slip";
    with.slip_rpm_per_N = 0.2;
    const auto slip_bic = [](const diagnose::Diagnosis& d) {
      const auto slip = std::find_if(d.candidates.begin(), d.candidates.end(),
                                     [](const diagnose::CandidateResult& c) { return c.id == "motor_slip"; });
      REQUIRE(slip != d.candidates.end());
      return slip->delta_bic;
    };
    const auto dilatant = diagnose_generated(with, seed, curve_with_phi(0.05), series);
    const auto flat = diagnose_generated(with, seed, curve_with_phi(0), series);
    std::printf("motor slip seed %llu: dilatant bed %s [%s] ΔBIC %.1f, constant packing %s ΔBIC %.1f\n",
                static_cast<unsigned long long>(seed), dilatant.verdict.c_str(),
                dilatant.effects.empty() ? "" : dilatant.effects.front().c_str(), slip_bic(dilatant),
                flat.verdict.c_str(), slip_bic(flat));
    INFO("seed " << seed << ": " << dilatant.text);
    CHECK((dilatant.verdict == "none" || names_first(dilatant, "motor_slip")));
    named += names_first(dilatant, "motor_slip");
    named_on_flat_packing += names_first(flat, "motor_slip");
    evidence_dilatant += slip_bic(dilatant);
    evidence_flat += slip_bic(flat);
    const auto null = diagnose_generated(prove::Hidden{}, seed, curve_with_phi(0.05), series);
    INFO("without it: " << null.text);
    CHECK(null.verdict == "none");
  }
  CHECK(named >= 2);
  CHECK(named_on_flat_packing < named);
  CHECK(evidence_dilatant < evidence_flat - 10);
}

TEST_CASE(
    "wall slip made by the proof's generator, clogging down each fill, is named with its clogging, and the same "
    "logs without it give none",
    "[diagnose][effects]") {
  // The generator caps τ/σ with a soft minimum at μ_w, which starts higher in each fill and clogs
  // down as e^{−t/t_cl} (catalogue C13); the diagnosis fits a hard cap falling as 1/(1 + t/t_c).
  // On a rising μ(I)-like curve (made for these tests) the cap at 0.9 of the bulk's highest τ/σ
  // flattens the fast half of the curve, and the start of each fill reads higher.
  const prove::BedCurve curve = mu_of_I_curve(0);
  const std::vector<prove::LogDesign> two_heights = {log_at(3, 0), log_at(5, 0)};
  int named = 0, with_clogging = 0;
  for (std::uint64_t seed : {4u, 5u, 6u}) {
    prove::Hidden with;
    with.effect = "wall_slip";
    with.mu_w = 0.9 * (0.30 + 0.2 * 0.06 / 0.11);  // about 0.9 of the curve's τ/σ at I ≈ 0.06
    with.mu_w_clog_rise = 0.08;
    with.clog_time_s = 300;  // faster than the proof's 1500 s, so that it shows within a fill
    const auto d = diagnose_generated(with, seed, curve, two_heights);
    const auto slip = std::find_if(d.candidates.begin(), d.candidates.end(),
                                   [](const diagnose::CandidateResult& c) { return c.id == "wall_slip"; });
    REQUIRE(slip != d.candidates.end());
    std::printf("wall slip with clogging seed %llu: %s [%s], ΔBIC %.1f, clog rise %.3f\n",
                static_cast<unsigned long long>(seed), d.verdict.c_str(),
                d.effects.empty() ? "" : d.effects.front().c_str(), slip->delta_bic,
                slip->parameters.count("clog_rise") ? slip->parameters.at("clog_rise") : -1.0);
    INFO("seed " << seed << ": " << d.text);
    named += names_first(d, "wall_slip");
    // The fitted form differs from the generator's, so its size does not match 0.08; that the cap
    // falls within the fill is what must show.
    with_clogging += names_first(d, "wall_slip") && slip->parameters.count("clog_rise") == 1 &&
                     slip->parameters.at("clog_rise") > 0.02;
    CHECK(diagnose_generated(prove::Hidden{}, seed, curve, two_heights).verdict == "none");
  }
  CHECK(named == 3);
  CHECK(with_clogging >= 2);
}
