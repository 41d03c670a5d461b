// `rheo prove make`: concealed-effect cases for a blind test of `rheo diagnose`, each in its own
// folder with its logs and, apart, its truth.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/commands.hpp"
#include "profile/rig_profile.hpp"
#include "prove/case.hpp"
#include "prove/curve.hpp"

namespace rheo::app {
namespace {

struct ProveMakeArgs {
  int cases = 20;
  std::uint64_t seed = 1;
  std::string effects;
  std::string out;
  std::string curve = RHEO_BUNDLED_CURVE;
  std::string profile = "opalinski-2016";
};

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

void run_prove_make(const ProveMakeArgs& args) {
  const auto rig = profile::resolve_profile(args.profile);
  const auto curve = prove::read_bed_curve(args.curve);
  const auto specs = prove::draw_cases(args.cases, args.seed, split_list(args.effects));
  const std::filesystem::path out(args.out);
  std::filesystem::create_directories(out);
  nlohmann::json index = {{"format", "rheo-prove-cases/1"},
                          {"seed", args.seed},
                          {"curve", std::filesystem::absolute(args.curve).string()},
                          {"rig", rig.id},
                          {"cases", nlohmann::json::array()}};
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const std::string name = fmt::format("case-{:03d}", k + 1);
    const auto c = prove::make_case(specs[k], curve, rig);
    prove::write_case(c, out / name);
    nlohmann::json logs = nlohmann::json::array();
    for (std::size_t i = 0; i < c.logs.size(); ++i) logs.push_back(name + "/log" + std::to_string(i + 1) + ".csv");
    // The index names what a diagnosis reads; each truth stays in its folder's truth.json.
    index["cases"].push_back({{"id", name}, {"logs", logs}, {"truth", name + "/truth.json"}});
    std::cerr << fmt::format("rheo prove: {} ({} log{})\n", name, c.logs.size(), c.logs.size() == 1 ? "" : "s");
  }
  std::ofstream(out / "cases.json") << index.dump(2) << "\n";
  std::cout << fmt::format("rheo prove: {} cases in {} (index cases.json)\n", specs.size(), out.string());
}

}  // namespace

void add_prove_commands(CLI::App& rheo) {
  auto* prove = rheo.add_subcommand("prove", "blind test of the diagnosis on concealed-effect cases");
  prove->require_subcommand(1);
  static ProveMakeArgs args;
  auto* make = prove->add_subcommand("make", "write N concealed-effect cases (logs, case.json; truth.json apart) and cases.json");
  make->add_option("--cases", args.cases, "number of cases (at least 20 % are null cases)")->check(CLI::NonNegativeNumber);
  make->add_option("--seed", args.seed, "seed of the whole set (each case records its own)");
  make->add_option("--effects", args.effects, "comma-separated effect ids to draw from (default: all 17)");
  make->add_option("--out", args.out, "folder for the case folders and cases.json")->required();
  make->add_option("--curve", args.curve, "simulated curve (rheo simulate --json) the beds follow")->capture_default_str();
  make->add_option("--profile", args.profile, "rig profile (file or id)")->capture_default_str();
  make->callback([] { run_prove_make(args); });
}

}  // namespace rheo::app
