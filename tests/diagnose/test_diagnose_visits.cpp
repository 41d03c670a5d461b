// The diagnosis on visit tables from an independent generator (visit_level_generator.hpp): nulls
// over many seeds, noise levels and calibration offsets, and effects written in other forms.
#include <catch2/catch.hpp>
#include <cstdio>

#include "diagnose/diagnosis.hpp"
#include "visit_level_generator.hpp"

using namespace rheo::diagnose;
using namespace rheo::diagnose::testing;

TEST_CASE("dev: print diagnoses", "[diagnose][dev]") {
  Design d;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto in = make_input(d, {}, seed);
    const auto r = diagnose(in);
    std::printf("null seed %llu: %s %s | %s\n", (unsigned long long)seed, r.verdict.c_str(),
                r.effects.empty() ? "" : r.effects[0].c_str(), r.text.c_str());
  }
  Design two = d;
  two.sigma_Pa = {4000, 12000};
  auto cohesion = [](const VisitConditions& c, std::mt19937_64&) { return 400.0 / c.sigma_Pa; };
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto r = diagnose(make_input(two, cohesion, seed));
    std::printf("cohesion seed %llu: %s %s | %s\n", (unsigned long long)seed, r.verdict.c_str(),
                r.effects.empty() ? "" : r.effects[0].c_str(), r.text.c_str());
  }
  auto friction = [](const VisitConditions& c, std::mt19937_64&) {
    return -0.06 / (1 + std::pow(100.0 / c.gamma_dot_per_s, 3));
  };
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto r = diagnose(make_input(two, friction, seed));
    std::printf("friction seed %llu: %s %s | %s\n", (unsigned long long)seed, r.verdict.c_str(),
                r.effects.empty() ? "" : r.effects[0].c_str(), r.text.c_str());
  }
}
