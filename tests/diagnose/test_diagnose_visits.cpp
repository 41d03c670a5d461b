// The diagnosis on visit tables from an independent generator (visit_level_generator.hpp): nulls
// over many seeds, noise levels and calibration offsets, and each effect written in a form other
// than its candidate's, in a design that can identify it — and the same design without it.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <map>

#include "diagnose/diagnosis.hpp"
#include "visit_level_generator.hpp"

using namespace rheo::diagnose;
using namespace rheo::diagnose::testing;

namespace {

bool names(const Diagnosis& d, const std::string& id) {
  return !d.effects.empty() && d.effects.front() == id && d.verdict == "effect";
}
bool names_or_cannot_tell(const Diagnosis& d, const std::string& id) {
  if (names(d, id)) return true;
  return d.verdict == "unidentifiable" && std::find(d.effects.begin(), d.effects.end(), id) != d.effects.end();
}

struct Case {
  std::string id;
  Design design;
  Effect effect;
  bool cannot_tell_allowed = false;
};

Design two_stresses() {
  Design d;
  d.sigma_Pa = {4000, 12000};
  return d;
}

std::vector<Case> effect_cases() {
  std::vector<Case> cases;
  // A1: bridges of a fixed cohesion, τ = c + μσ, at two normal stresses.
  cases.push_back({"capillary_cohesion", two_stresses(),
                   [](const VisitConditions& c, std::mt19937_64&) { return 300.0 / c.sigma_Pa; }});
  // A2: Boyer's saturating μ(J) with J = ηγ̇/σ (the candidate is linear in J).
  cases.push_back({"bridge_lubrication", two_stresses(), [](const VisitConditions& c, std::mt19937_64&) {
                     const double J = 0.02 * c.gamma_dot_per_s / c.sigma_Pa;
                     return 0.38 * J / (J + 0.005);
                   }});
  // A3: a power-law weakening in the slip speed (the candidate is Stribeck's Gaussian), at two
  // bed heights: at one, a step in n could as well be the seal's load part (catalogue C12).
  Design friction = two_stresses();
  friction.delta_mm = {3.0, 6.0};
  cases.push_back({"rate_dependent_friction", friction, [](const VisitConditions& c, std::mt19937_64&) {
                     return -0.05 / (1 + std::pow(120.0 / c.gamma_dot_per_s, 3));
                   }});
  // A5: three moistures, the grains softening above about 15 % (an exponential approach).
  {
    Design d;
    d.sigma_Pa = {8000, 8000, 8000};
    d.moisture_pct = {10, 14, 18};
    cases.push_back({"grain_softening", d, [](const VisitConditions& c, std::mt19937_64&) {
                       return -0.08 * (1 - std::exp(-std::max(0.0, c.moisture_pct - 15.0) / 1.5));
                     }});
  }
  // B6: a linear μ(I) (da Cruz et al. 2005's 2D form) the simulation lacks, at two stresses.
  cases.push_back({"inertial_rheology", two_stresses(), [](const VisitConditions& c, std::mt19937_64&) {
                     const double I = c.gamma_dot_per_s * 0.3e-3 * std::sqrt(1450 / c.sigma_Pa);
                     return 1.2 * I;
                   }});
  // B8: cohesion fading exponentially with I.
  cases.push_back({"cohesive_rheology", two_stresses(), [](const VisitConditions& c, std::mt19937_64&) {
                     const double I = c.gamma_dot_per_s * 0.3e-3 * std::sqrt(1450 / c.sigma_Pa);
                     return 600.0 / c.sigma_Pa * std::exp(-I / 0.01);
                   }});
  // B9: a band 1.2 mm wide at bed heights of 3 and 6 mm (rates ×2.5 and ×5).
  {
    Design d;
    d.sigma_Pa = {8000, 8000};
    d.delta_mm = {3.0, 6.0};
    cases.push_back({"shear_localisation", d, [](const VisitConditions& c, std::mt19937_64&) {
                       const double k = c.delta_mm / 1.2;
                       return c.scale * (c.sim_at_rate(c.gamma_dot_per_s * k) - c.sim_at_rate(c.gamma_dot_per_s));
                     }});
  }
  // C11: slip of 2 rpm per N of F_t, the cell slower than recorded; it shows only where the curve
  // rises at low speed (a steep curve here), and two bed heights part it from a shear band.
  Design slip;
  slip.curve_I0 = 0.004;
  slip.sigma_Pa = {8000, 8000};
  slip.delta_mm = {3.0, 6.0};
  cases.push_back({"motor_slip", slip, [](const VisitConditions& c, std::mt19937_64&) {
                     const double f = std::max(0.05, 1 - 2.0 * c.Ft_N / c.n_rpm);
                     return c.scale * (c.sim_at_rate(c.gamma_dot_per_s * f) - c.sim_at_rate(c.gamma_dot_per_s));
                   }});
  // C12: a seal whose friction falls as 1/(1 + n/n_0), tared only at the lowest and highest speed,
  // at two bed heights (a seal follows n, a frictional step γ̇).
  {
    Design d;
    d.sigma_Pa = {8000, 8000};
    d.delta_mm = {3.0, 6.0};
    d.tare_first_last = true;
    cases.push_back({"seal_friction", d, [](const VisitConditions& c, std::mt19937_64&) {
                       auto g = [](double n) { return 1.5 / (1 + n / 20.0); };
                       const double lo = c.lowest_rpm, hi = c.highest_rpm;
                       const double interp = g(lo) + (g(hi) - g(lo)) * (c.n_rpm - lo) / (hi - lo);
                       const double tf = 3 * 0.175 / (2 * 3.14159265 * (std::pow(0.055, 3) - std::pow(0.040, 3)));
                       return tf * (g(c.n_rpm) - interp) / c.sigma_Pa;
                     }});
  }
  // C13: the bed slides on the paper once τ/σ would pass 0.44.
  {
    Design d;
    // One bed height: a cap and a frictional weakening may look alike (the Mooney test needs two).
    cases.push_back({"wall_slip", d,
                     [](const VisitConditions& c, std::mt19937_64&) {
                       const double bulk = 0.05 + c.scale * c.sim_at_rate(c.gamma_dot_per_s);
                       return std::min(0.0, 0.44 - bulk);
                     },
                     true});
  }
  // C15: the zero of F_t as a random walk plus a trend of 1.5 N/h, seen through the tare's time.
  {
    Design d;
    d.up_down = true;
    cases.push_back({"load_cell_drift", d, [](const VisitConditions& c, std::mt19937_64& rng) {
                       std::normal_distribution<double> z(0, 1);
                       const double walk_N = 0.01 * z(rng);
                       const double tf = 3 * 0.175 / (2 * 3.14159265 * (std::pow(0.055, 3) - std::pow(0.040, 3)));
                       return tf * (1.5 * c.tare_gap_s / 3600.0 + walk_N) / c.sigma_Pa;
                     }});
  }
  // C16: weakening by vibration ∝ n², at two bed heights so that n and γ̇ part.
  {
    Design d;
    d.sigma_Pa = {8000, 8000};
    d.delta_mm = {3.0, 6.0};
    cases.push_back({"centrifugal_vibration", d,
                     [](const VisitConditions& c, std::mt19937_64&) { return -0.05 * std::pow(c.n_rpm / 300.0, 2); }});
  }
  // C17: drying that takes τ/σ down linearly with elapsed time, in up-down sweeps (time and rate part).
  Design drying;
  drying.up_down = true;
  drying.repetitions = 2;
  cases.push_back({"moisture_loss", drying,
                   [](const VisitConditions& c, std::mt19937_64&) { return -0.06 * c.elapsed_s / 3000.0; }});
  // C18: τ/σ falling by 0.004 per K of the recorded band temperature.
  {
    Design d;
    d.temperature = true;
    cases.push_back(
        {"frictional_heating", d, [](const VisitConditions& c, std::mt19937_64&) { return -0.004 * (c.temp_c - 20); }});
  }
  return cases;
}

// The test curve as a small DEM strip would give it: each point off by N(0, 0.012²), the SE it
// states.
constexpr double strip_se = 0.012;
void as_from_a_small_strip(SimulatedCurve& curve, std::uint64_t seed) {
  std::mt19937_64 rng(seed + 7);
  std::normal_distribution<double> z(0, strip_se);
  for (auto& p : curve.points) {
    p.ratio += z(rng);
    p.ratio_se = strip_se;
  }
}

}  // namespace

TEST_CASE("on data with nothing added the diagnosis answers none in at least 95 % of cases", "[diagnose][null]") {
  // Seeds × noise levels × calibration offsets × designs: a calibration offset is not physics.
  const std::vector<std::pair<double, double>> offsets = {{0.0, 1.0}, {0.08, 1.25}, {-0.06, 0.85}};
  const std::vector<double> noise = {0.002, 0.006};
  std::vector<Design> designs(3);
  designs[1] = two_stresses();
  designs[2].up_down = true;
  designs[2].repetitions = 2;
  int cases = 0, none = 0;
  std::map<std::string, int> named;
  std::uint64_t seed = 100;
  for (const auto& design : designs)
    for (const auto& [level, scale] : offsets)
      for (double sd : noise) {
        for (int k = 0; k < 2; ++k) {
          Design d = design;
          d.level = level;
          d.scale = scale;
          d.visit_sd = sd;
          d.fill_sd = 1.5 * sd;
          const auto r = diagnose(make_input(d, {}, ++seed));
          ++cases;
          if (r.verdict == "none")
            ++none;
          else
            named[r.verdict + ":" + (r.effects.empty() ? "" : r.effects.front())]++;
        }
      }
  for (const auto& [what, count] : named) std::printf("null cases answered %s: %d\n", what.c_str(), count);
  std::printf("null cases: %d, none: %d\n", cases, none);
  CHECK(none >= 0.95 * cases);
}

TEST_CASE("each effect, made in another form, is named in a design that can identify it", "[diagnose][effects]") {
  // Per effect, three seeds: named in at least two (a miss near the detection limit is `none`), never
  // misnamed; the same design without the effect is `none` every time.
  int right = 0, total = 0;
  for (const auto& c : effect_cases()) {
    int found = 0, wrong = 0;
    for (std::uint64_t seed : {11u, 12u, 13u}) {
      const auto with = diagnose(make_input(c.design, c.effect, seed));
      const auto without = diagnose(make_input(c.design, {}, seed));
      const bool ok = c.cannot_tell_allowed ? names_or_cannot_tell(with, c.id) : names(with, c.id);
      found += ok;
      wrong += !ok && with.verdict != "none";
      std::printf("%-24s seed %llu: %s [%s]; without: %s\n", c.id.c_str(), static_cast<unsigned long long>(seed),
                  with.verdict.c_str(), with.effects.empty() ? "" : with.effects.front().c_str(),
                  without.verdict.c_str());
      INFO(c.id << " seed " << seed << " without the effect: " << without.text);
      CHECK(without.verdict == "none");
    }
    INFO(c.id);
    CHECK(found >= 2);
    CHECK(wrong == 0);
    right += found;
    total += 3;
  }
  std::printf("effects named: %d of %d\n", right, total);
}

TEST_CASE("an effect that only moves the level is absorbed by the calibration and said so", "[diagnose][effects]") {
  // Rolling resistance raises τ/σ at every rate: no candidate may claim it, and the diagnosis says
  // which candidates these data cannot test.
  const auto r = diagnose(make_input(
      Design{}, [](const VisitConditions&, std::mt19937_64&) { return 0.07; }, 5));
  CHECK(r.verdict == "none");
  bool rolling_said = false;
  for (const auto& c : r.candidates)
    if (c.id == "rolling_resistance") rolling_said = !c.constrained && !c.why_not.empty();
  CHECK(rolling_said);
}

TEST_CASE("cohesion at one normal stress lost above a rate cannot be told from rate-dependent friction",
          "[diagnose][effects]") {
  // One σ: the excess's 1/σ scaling is invisible, so a loss of cohesion above γ̇* and a frictional
  // weakening look alike; naming either one alone would be a guess.
  auto lost_cohesion = [](const VisitConditions& c, std::mt19937_64&) {
    return 500.0 / c.sigma_Pa * (1 - std::exp(-std::pow(150.0 / c.gamma_dot_per_s, 2)));
  };
  const auto r = diagnose(make_input(Design{}, lost_cohesion, 21));
  INFO(r.text);
  CHECK(r.verdict == "unidentifiable");
  CHECK(std::find(r.effects.begin(), r.effects.end(), "capillary_cohesion") != r.effects.end());
  CHECK(std::find(r.effects.begin(), r.effects.end(), "rate_dependent_friction") != r.effects.end());
  CHECK(r.separating_measurement.find("normal-stress series") != std::string::npos);
}

TEST_CASE("the fitted cohesion's interval covers the value put in", "[diagnose][parameters]") {
  const auto r = diagnose(make_input(
      two_stresses(), [](const VisitConditions& c, std::mt19937_64&) { return 300.0 / c.sigma_Pa; }, 31));
  REQUIRE(r.verdict == "effect");
  REQUIRE(r.parameters.contains("cohesion_Pa"));
  const auto& p = r.parameters.at("cohesion_Pa");
  CHECK(p.ci95_low < 300.0);
  CHECK(p.ci95_high > 300.0);
  CHECK(p.unit == "Pa");
  CHECK(r.fit_after.rmse < 0.5 * r.fit_before.rmse);
  CHECK(r.fit_after.bic < r.fit_before.bic - 10);
}

TEST_CASE("a simulated curve's own scatter is not read as physics when the curve states its SE", "[diagnose][null]") {
  // The recording follows the smooth test curve; the baseline is that curve as a small DEM strip
  // would give it: each point off by N(0, 0.012²), the SE it states. Two normal stresses, so every
  // point's error is seen by a fill of its own as a shape along γ̇.
  int with_se_none = 0, without_se_named = 0, cases = 0;
  for (std::uint64_t seed = 400; seed < 406; ++seed) {
    auto in = make_input(two_stresses(), {}, seed);
    as_from_a_small_strip(in.curves.front(), seed);
    const auto stated = diagnose(in);
    for (auto& p : in.curves.front().points) p.ratio_se = 0;
    const auto unstated = diagnose(in);
    std::printf("strip scatter seed %llu: with its SE %s, without %s [%s]\n", static_cast<unsigned long long>(seed),
                stated.verdict.c_str(), unstated.verdict.c_str(),
                unstated.effects.empty() ? "" : unstated.effects.front().c_str());
    INFO("seed " << seed << ": " << stated.text);
    with_se_none += stated.verdict == "none";
    without_se_named += unstated.verdict != "none";
    ++cases;
  }
  CHECK(with_se_none == cases);
  // The same curves with their SEs dropped: the scatter is then named as some effect, which is
  // what the SE prevents (this half fails if the curve's noise were too small to matter).
  CHECK(without_se_named >= cases / 2);
}

TEST_CASE("cohesion is still named against a curve that states its SE", "[diagnose][effects]") {
  // The power the SE costs: the same noisy baselines with 600 Pa of cohesion (c/σ = 0.15 and 0.05)
  // are named in 6 of 6 (ΔBIC −19 to −28); with 300 Pa only 1 of 6, and 1 more `unidentifiable`
  // (17 Dec 2026), where the points' errors could carry a part of the difference between the two
  // stresses, which read the curve at different rates.
  int named = 0, wrong = 0, cases = 0;
  for (std::uint64_t seed = 400; seed < 406; ++seed) {
    auto in = make_input(
        two_stresses(), [](const VisitConditions& c, std::mt19937_64&) { return 600.0 / c.sigma_Pa; }, seed);
    as_from_a_small_strip(in.curves.front(), seed);
    const auto d = diagnose(in);
    std::printf("cohesion on a noisy curve, seed %llu: %s [%s]\n", static_cast<unsigned long long>(seed),
                d.verdict.c_str(), d.effects.empty() ? "" : d.effects.front().c_str());

    named += names(d, "capillary_cohesion");
    wrong += !names(d, "capillary_cohesion") && d.verdict != "none";
    ++cases;
  }
  CHECK(named >= cases - 1);
  CHECK(wrong == 0);
}

TEST_CASE("cohesion in τ/σ and a looser packing in the bed height are named together, each alone by itself",
          "[diagnose][effects]") {
  // Two effects on two measurements are not rivals: cohesion (τ = c + μσ, at two normal stresses)
  // cannot explain a bed that rises with the rate, nor a packing law τ/σ. The packing here loosens
  // as 1 − exp(−γ̇/150) (the dilatancy candidate is linear in I), lifting a 3 mm bed by up to 75 µm
  // against an LVDT scatter of 4 µm per visit.
  Design d = two_stresses();
  d.height_fill_sd_mm = 0.05;
  d.height_visit_sd_mm = 0.004;
  const Effect cohesion = [](const VisitConditions& c, std::mt19937_64&) { return 400.0 / c.sigma_Pa; };
  const PackingLoss looser = [](const VisitConditions& c) { return 0.02 * (1 - std::exp(-c.gamma_dot_per_s / 150)); };
  auto has = [](const Diagnosis& r, const std::string& id) {
    return std::find(r.effects.begin(), r.effects.end(), id) != r.effects.end();
  };
  int both = 0, cohesion_alone = 0, packing_alone = 0, wrong = 0;
  const int seeds = 4;
  for (std::uint64_t seed = 500; seed < 500 + seeds; ++seed) {
    const auto r = diagnose(make_input(d, cohesion, seed, looser));
    INFO("both, seed " << seed << ": " << r.text);
    both += r.verdict == "effect" && r.effects.size() == 2 && has(r, "capillary_cohesion") && has(r, "dilatancy");
    const auto c = diagnose(make_input(d, cohesion, seed));
    cohesion_alone += names(c, "capillary_cohesion") && !has(c, "dilatancy");
    const auto p = diagnose(make_input(d, {}, seed, looser));
    packing_alone += names(p, "dilatancy") && !has(p, "capillary_cohesion");
    const auto n = diagnose(make_input(d, {}, seed));
    wrong += n.verdict != "none";
    std::printf("two measurements, seed %llu: both %s [%zu], cohesion %s, packing %s, null %s\n",
                static_cast<unsigned long long>(seed), r.verdict.c_str(), r.effects.size(), c.verdict.c_str(),
                p.verdict.c_str(), n.verdict.c_str());
  }
  CHECK(both == seeds);
  CHECK(cohesion_alone == seeds);
  CHECK(packing_alone == seeds);
  CHECK(wrong == 0);
}

TEST_CASE("debug print", "[.debug]") {
  for (const auto& c : effect_cases()) {
    if (c.id != "moisture_loss" && c.id != "motor_slip") continue;
    const auto r = diagnose(make_input(c.design, c.effect, 11));
    std::printf("%s: base heldout %.4f bic %.1f\n", c.id.c_str(), r.fit_before.heldout_rmse, r.fit_before.bic);
    for (const auto& k : r.candidates)
      if (k.constrained) std::printf("   %-24s dBIC %8.1f heldout %.4f\n", k.id.c_str(), k.delta_bic, k.heldout_rmse);
  }
}
