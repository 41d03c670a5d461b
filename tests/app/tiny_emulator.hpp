#pragma once
// An emulator for the CLI tests of `rheo sweep --refine`: the bundled one (its processes and box),
// with the tiny strip of sweep_fixture.hpp as its training runs' numerics, one rate and one normal
// stress, so that the runs it suggests take about a second each.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "sweep_fixture.hpp"

namespace rheo::test {

inline std::string bundled() { return source_path("examples/emulator/opalinski-2016.json"); }

// Written as DIR/tiny.json.
inline std::filesystem::path tiny_emulator(const std::filesystem::path& dir) {
  auto j = nlohmann::json::parse(slurp(bundled()));
  // One record per rate (max-spin-up-strain 0): the sweep's plumbing is under test, and recording
  // a 160-grain strip again at 200 1/s runs it into a marginal 5.01 % overlap (seed 1001).
  j["provenance"]["dem"] = {{"particles", 160},       {"strip-length-mm", 2},   {"min-layer-diameters", 10},
                            {"kappa", 2000},          {"max-strain", 0.3},      {"transient-strain", 0.05},
                            {"sample-strain", 0.01},  {"settle-time-s", 0.001}, {"compaction-time-s", 0.001},
                            {"max-spin-up-strain", 0}};
  j["provenance"]["rates_per_s"] = {200};
  j["provenance"]["normal_stresses_Pa"] = {2000};
  return write_file(dir / "tiny.json", j.dump());
}

}  // namespace rheo::test
