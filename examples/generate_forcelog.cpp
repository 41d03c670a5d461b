// examples/generate_forcelog: writes the bundled example force logs from the stated bed model of
// examples/synthetic_rheometer.hpp. The files in examples/ are its output with the defaults
// below (a test regenerates them and compares byte for byte).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "examples/synthetic_rheometer.hpp"
#include "forcelog/write.hpp"
#include "profile/rig_profile.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Generate a synthetic rheo-forcelog/1 log of a whole test plan from a stated bed model"};
  std::string rig_id = "opalinski-2016", material = "semolina (synthetic)", out;
  rheo::examples::PowderModel powder;
  rheo::examples::TestPlan plan;
  rheo::examples::SealFriction seal;
  app.add_option("--rig", rig_id, "rig profile (file or id)")->capture_default_str();
  app.add_option("--material", material, "material name")->capture_default_str();
  app.add_option("--moisture-pct", powder.moisture_pct, "moisture content, % w/w")->capture_default_str();
  app.add_option("--fn-at-rest-N", powder.Fn_at_rest_N, "normal load-cell reading on a resting bed (< 0 tension)")
      ->capture_default_str();
  app.add_option("--seed", plan.seed, "noise seed")->capture_default_str();
  app.add_option("--rate-hz", plan.sample_rate_hz, "sample rate")->capture_default_str();
  app.add_option("--repetitions", plan.repetitions, "repetitions of the plan")->capture_default_str();
  app.add_option("--speeds", plan.speeds_rpm, "cell speeds, rpm")->delimiter(',');
  app.add_option("-o,--output", out, "output file ('-' = standard output)")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto rig = rheo::profile::resolve_profile(rig_id);
    const auto log = rheo::examples::generate_log(rig, powder, seal, plan, material);
    if (out == "-")
      rheo::forcelog::write_forcelog(log, std::cout);
    else
      rheo::forcelog::write_forcelog(log, out);
  } catch (const std::exception& e) {
    std::cerr << "generate_forcelog: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
