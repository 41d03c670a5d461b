// `rheo prove make` end to end: case folders with their logs, case.json and truth.json apart,
// the cases.json index, logs that `rheo reduce` reads, and a clear error for an unknown effect.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "run_command.hpp"

using namespace rheo::test;

TEST_CASE("rheo prove make writes the case folders and their index", "[cli][prove]") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-prove";
  std::filesystem::remove_all(dir);
  const auto r = run_command(rheo_binary() + " prove make --cases 5 --seed 2 --out " + dir.string());
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  const auto index = nlohmann::json::parse(slurp(dir / "cases.json"));
  REQUIRE(index["cases"].size() == 5);
  int nulls = 0;
  for (const auto& c : index["cases"]) {
    const auto folder = dir / c["id"].get<std::string>();
    CHECK(std::filesystem::exists(folder / "case.json"));
    CHECK(std::filesystem::exists(folder / "truth.json"));
    CHECK(slurp(folder / "case.json").find("truth") == std::string::npos);
    for (const auto& log : c["logs"]) CHECK(std::filesystem::exists(dir / log.get<std::string>()));
    nulls += nlohmann::json::parse(slurp(folder / "truth.json"))["effect"] == "none";
  }
  CHECK(nulls >= 1);
  const auto first_log = dir / index["cases"][0]["logs"][0].get<std::string>();
  CHECK(run_command(rheo_binary() + " reduce --quiet " + first_log.string()).exit_status == 0);

  const auto bad =
      run_command(rheo_binary() + " prove make --cases 2 --effects telepathy --out " + (dir / "bad").string());
  CHECK(bad.exit_status == 1);
  CHECK(bad.err.find("telepathy") != std::string::npos);
}
