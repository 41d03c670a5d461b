#pragma once
// A tiny sweep for the CLI tests: 160 grains on a 2 mm strip, strain 0.3 per rate (about a
// second per run). kappa = 2000: at kappa = 1000 this strip blew up in preparation for some seeds.
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "run_command.hpp"

namespace rheo::test {

inline std::string tiny_design(const std::string& name, const std::string& design_lines,
                               const std::string& rates = "[200]") {
  return "[sweep]\nname = \"" + name + "\"\n" + design_lines + "\nrates_per_s = " + rates +
         "\nnormal_stress_Pa = [2000]\n"
         "[numerics]\nparticles = 160\nstrip-length-mm = 2\nmin-layer-diameters = 10\nkappa = 2000\n"
         "max-strain = 0.3\ntransient-strain = 0.05\nsample-strain = 0.01\nsettle-time-s = 0.001\n"
         "compaction-time-s = 0.001\n";
}

inline std::filesystem::path write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

inline std::filesystem::path fresh_dir(const std::string& name) {
  auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

struct StoredRun {
  nlohmann::json parameters, result;
  bool operator==(const StoredRun&) const = default;
};

// The simulations of a store by run (their parameters without the "sweep" block, which says which
// sweep asked for it), with the wall-clock fields of the result left out: everything else of a
// deterministic run is the same wherever it ran.
inline std::map<std::string, StoredRun> runs_of(const std::filesystem::path& db) {
  const auto r = run_command("sqlite3 -separator '\t' '" + db.string() +
                             "' \"SELECT parameters_json, result_json FROM simulations\"");
  std::map<std::string, StoredRun> runs;
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    const auto tab = line.find('\t');
    if (tab == std::string::npos) continue;
    auto result = nlohmann::json::parse(line.substr(tab + 1));
    result.erase("preparation_wall_s");
    result.erase("shear_wall_s");
    const auto parameters = nlohmann::json::parse(line.substr(0, tab));
    auto key = parameters;
    key.erase("sweep");
    runs[key.dump()] = {parameters, result};
  }
  return runs;
}

}  // namespace rheo::test
