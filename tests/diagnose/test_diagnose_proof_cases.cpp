// Two cases of the blind proof, drawn exactly as `rheo prove` draws them (prove::draw_cases and
// make_case on the bundled DEM curve), diagnosed as it diagnoses them. Each once went wrong.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"
#include "profile/rig_profile.hpp"
#include "prove/case.hpp"
#include "prove/curve.hpp"
#include "reduction/visits.hpp"

using namespace rheo;

namespace {

const std::string curve_file = std::string(RHEO_SOURCE_DIR) + "/examples/dem-opalinski-2016-14pct.json";

nlohmann::json curve_json() {
  std::ifstream in(curve_file);
  return nlohmann::json::parse(in);
}

// The case `spec` makes on the bundled DEM curve, diagnosed as `rheo prove` diagnoses it.
diagnose::Diagnosis spec_case(const prove::CaseSpec& spec, prove::Truth* truth = nullptr) {
  const auto rig = profile::load_profile(std::string(RHEO_SOURCE_DIR) + "/hw-profiles/opalinski-2016.toml");
  const auto c = prove::make_case(spec, prove::bed_curve_from_json(curve_json(), curve_file), rig);
  if (truth) *truth = c.truth;
  std::vector<profile::RigProfile> rigs(c.logs.size(), rig);
  reduction::ReduceOptions options;
  options.skip_unsteady = true;
  diagnose::DiagnosisInput in;
  in.visits = reduction::reduce_visits(c.logs, rigs, options);
  in.rigs = rigs;
  in.curves = {diagnose::simulated_curve_from_json(curve_json(), curve_file)};
  for (const auto& log : c.logs) {
    in.log_sources.push_back(log.source);
    if (const auto* after = log.find_metadata("moisture_after_pct"))
      in.log_metadata_moisture_after[log.source] = *after;
  }
  return diagnose::diagnose(in);
}

// Case `number` (1-based, as in the proof's folders) of `rheo prove --cases N --seed S [--effects E]`.
diagnose::Diagnosis proof_case(int cases, std::uint64_t seed, const std::vector<std::string>& effects, int number,
                               prove::Truth* truth = nullptr) {
  return spec_case(prove::draw_cases(cases, seed, effects).at(static_cast<std::size_t>(number - 1)), truth);
}

// Case `number` of `rheo prove --cases 120 --seed S`, whose truth is `effect` where its design
// cannot identify it: the answer must be `unidentifiable` and name each of `named`.
void check_undecided(std::uint64_t seed, int number, const std::string& effect, const std::vector<std::string>& named,
                     diagnose::Diagnosis* out = nullptr) {
  prove::Truth truth;
  auto d = proof_case(120, seed, {}, number, &truth);
  REQUIRE(truth.effect == effect);
  REQUIRE_FALSE(truth.identifiable);
  INFO(d.text);
  REQUIRE(d.verdict == "unidentifiable");
  for (const auto& id : named) {
    INFO(id);
    CHECK(std::find(d.effects.begin(), d.effects.end(), id) != d.effects.end());
  }
  if (out) *out = std::move(d);
}

}  // namespace

TEST_CASE("a null case with lumps at one speed in two of three fills names no motor slip", "[diagnose]") {
  // rheo prove --cases 100 --seed 11 --effects none, case 14: tares first and last only, lumps at
  // 10 rpm in fills 2 and 3. Motor slip followed them with its slip at the top of its range (3 rpm
  // per N, the cell 40 % slower than recorded) and was named, the worst answer a null can get.
  prove::Truth truth;
  const auto d = proof_case(100, 11, {"none"}, 14, &truth);
  REQUIRE(truth.effect == "none");
  REQUIRE(truth.outlier_visits.size() >= 2);
  CHECK(d.verdict == "none");
}

TEST_CASE("a frictional heating of 3 K beside a lump is named", "[diagnose]") {
  // rheo prove --cases 120 --seed 2026, case 59: τ/σ falls by 0.0012 per K on a heating check.
  // The lump (fill 2, 75 rpm down) set the outlier screen's scale while the two fills' offsets were
  // in it, and stayed in; the heating's footprint (0.0012 RMS) is under the 0.002 floor but its
  // evidence (ΔBIC −45) is three times the naming threshold.
  prove::Truth truth;
  const auto d = proof_case(120, 2026, {}, 59, &truth);
  REQUIRE(truth.effect == "frictional_heating");
  REQUIRE(d.verdict == "effect");
  REQUIRE_FALSE(d.effects.empty());
  CHECK(d.effects.front() == "frictional_heating");
  REQUIRE(truth.outlier_visits.size() == 1);
  CHECK(std::count(d.visit_used.begin(), d.visit_used.end(), 0) == 1);  // the lump, left out
}

TEST_CASE("moisture loss within the tie threshold of an immaterial drift is named as undecided, not missed",
          "[diagnose]") {
  // rheo prove --cases 120 --seed 2026, case 50: a drying on the drift check. A zero drift fits
  // best (ΔBIC −38.6) but moves τ/σ by 0.0008, below the repeatability; the drying fits within
  // 4.2 of it and moves τ/σ by 0.003. The answer was none; the data cannot tell which of the two
  // it is, and one of them matters.
  check_undecided(2026, 50, "moisture_loss", {"moisture_loss", "load_cell_drift"});
}

TEST_CASE("grain softening at one moisture without a thermometer is named beside the heating it looks like",
          "[diagnose]") {
  // rheo prove --cases 120 --seed 2027, case 8: softening on the plain design (one moisture, no
  // bed thermocouple). The band warming past Tg(X) looks like heating (catalogue A5, C18), and one
  // moisture level cannot fit the softening law, so the data exclude it no more than heating. The
  // answer named heating among its undecided laws but not softening.
  diagnose::Diagnosis d;
  check_undecided(2027, 8, "grain_softening", {"frictional_heating", "grain_softening"}, &d);
  const auto notes = d.baseline.at("notes").dump();
  CHECK(notes.find("grain_softening looks like frictional_heating here and cannot be tested") != std::string::npos);
}

TEST_CASE("viscous lubrication made by Boyer's law on a normal-stress series is named as lubrication, not as mu(I)",
          "[diagnose]") {
  // The generator's excess is Boyer's (μ2 − μ1)/(1 + J0/J) + J + 2.5 φ_m √J (catalogue A2), led by
  // its √J term at these J (1e-6 to 1e-4). The candidate fits a power of J with its exponent free
  // (and the linear and saturating forms); μ(I), in γ̇/√σ, must fit it worse on three loads.
  int named = 0, as_inertial = 0;
  for (std::uint64_t seed : {21u, 22u, 23u, 24u}) {
    prove::CaseSpec spec;
    spec.effect = "bridge_lubrication";
    spec.design = "sigma_series";
    spec.size = 3e-3;  // η, Pa s
    spec.seed = seed;
    prove::Truth truth;
    const auto d = spec_case(spec, &truth);
    const auto exponent = d.parameters.find("J_exponent");
    std::printf("lubrication η 3e-3 Pa s seed %llu: %s [%s] (truth λ %.0f), J exponent %.2f\n",
                static_cast<unsigned long long>(seed), d.verdict.c_str(),
                d.effects.empty() ? "" : d.effects.front().c_str(), truth.signal_noncentrality,
                exponent == d.parameters.end() ? 0.0 : exponent->second.value);
    INFO(d.text);
    named += !d.effects.empty() && d.effects.front() == "bridge_lubrication";
    as_inertial += d.verdict == "effect" && d.effects.front() == "inertial_rheology";
  }
  CHECK(named >= 3);
  CHECK(as_inertial == 0);
}
