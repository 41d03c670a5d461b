#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "daq/spider8/assumptions.hpp"

using namespace rheo::daq::spider8;
using Catch::Matchers::Contains;

TEST_CASE("a profile's [amplifier.assumptions] override the defaults by name") {
  Assumptions a;
  apply_overrides(
      a,
      {{"ring_rows", 20000}, {"settling_ms", 250}, {"bdr_code_76800", 1416}, {"reset_state_refuses_other_commands", 0}},
      "lab.toml");
  CHECK(a.ring_rows == 20000);
  CHECK(a.settling == std::chrono::milliseconds(250));
  CHECK(a.bdr_codes.at(76800) == 1416);
  CHECK_FALSE(a.reset_state_refuses_other_commands);
  CHECK(a.bdr_codes.at(9600) == 1408);  // untouched
}

TEST_CASE("an unknown or malformed assumption names the profile and the key") {
  Assumptions a;
  CHECK_THROWS_WITH(apply_overrides(a, {{"ring_size", 1}}, "lab.toml"),
                    Contains("lab.toml: 'amplifier.assumptions.ring_size': not a SPIDER8 assumption; known:"));
  CHECK_THROWS_WITH(apply_overrides(a, {{"ring_rows", 1.5}}, "lab.toml"),
                    Contains("'amplifier.assumptions.ring_rows': expected a whole number"));
  CHECK_THROWS_WITH(apply_overrides(a, {{"bdr_code_fast", 1}}, "lab.toml"), Contains("expected bdr_code_<baud>"));
}
