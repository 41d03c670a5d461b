// `rheo sweep --refine E.json --runs K` as a user runs it: it plans the very points `rheo emulator
// suggest` writes, writes that design beside the store, stores the runs once (the same command
// again stores none), and refuses a missing or doubled choice of design, --runs 0 and grains other
// than the emulator's.
#include <catch2/catch.hpp>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "tiny_emulator.hpp"

using namespace rheo::test;
using Catch::Matchers::Contains;

namespace {

// The [[point]] rows of a suggested design, in order: name -> value.
std::vector<std::map<std::string, double>> design_rows(const std::string& toml) {
  std::vector<std::map<std::string, double>> rows;
  std::istringstream lines(toml);
  std::string line;
  bool in_point = false;
  const std::regex assignment(R"(^([a-z-]+) = ([-0-9.eE+]+)$)");
  while (std::getline(lines, line)) {
    if (line == "[[point]]") {
      rows.emplace_back();
      in_point = true;
    } else if (line.rfind('[', 0) == 0) {
      in_point = false;
    } else if (std::smatch m; in_point && std::regex_match(line, m, assignment)) {
      rows.back()[m[1]] = std::stod(m[2]);
    }
  }
  return rows;
}

}  // namespace

TEST_CASE("rheo sweep --refine --list plans the points rheo emulator suggest writes") {
  const auto dir = fresh_dir("cli-sweep-refine-list");
  const auto suggested = dir / "suggested.toml";
  const auto s =
      run_command(rheo_binary() + " emulator suggest " + bundled() + " --runs 2 --seed 5 --out " + suggested.string());
  INFO(s.err);
  REQUIRE(s.exit_status == 0);
  const auto rows = design_rows(slurp(suggested));
  REQUIRE(rows.size() == 2);
  const auto listed = run_command(rheo_binary() + " sweep --list --refine " + bundled() + " --runs 2 --refine-seed 5");
  INFO(listed.err);
  REQUIRE(listed.exit_status == 0);
  CHECK_THAT(listed.err, Contains("not written"));
  // "  run point  mu  mu-rol  damping  sigma_Pa  seed  kappa", one line per run.
  std::istringstream lines(listed.out);
  std::string line;
  std::vector<std::vector<double>> runs;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#' || line.find("run") != std::string::npos) continue;
    std::istringstream fields(line);
    std::vector<double> values;
    for (double v; fields >> v;) values.push_back(v);
    runs.push_back(values);
  }
  REQUIRE(runs.size() == 2);
  CHECK_THAT(listed.out, Contains("mu") && Contains("mu-rol") && Contains("damping"));
  for (std::size_t k = 0; k < 2; ++k) {
    REQUIRE(runs[k].size() == 8);
    CHECK(runs[k][1] == static_cast<double>(k + 1));
    // %.6g of the design's 4-decimal values prints them exactly.
    CHECK(runs[k][2] == Approx(rows[k].at("mu")).margin(1e-9));
    CHECK(runs[k][3] == Approx(rows[k].at("mu-rol")).margin(1e-9));
    CHECK(runs[k][4] == Approx(rows[k].at("damping")).margin(1e-9));
    CHECK(runs[k][5] == 8000);  // the training runs' sigma_n
    CHECK(runs[k][6] == 1005);  // 1000 + the seed
  }
  // Another seed, other candidates: other points.
  const auto other = run_command(rheo_binary() + " sweep --list --refine " + bundled() + " --runs 2 --refine-seed 6");
  REQUIRE(other.exit_status == 0);
  CHECK(other.out != listed.out);
}

TEST_CASE("rheo sweep --refine stores the suggested runs once and writes their design beside the store") {
  const auto dir = fresh_dir("cli-sweep-refine");
  const auto emulator = tiny_emulator(dir).string();
  const auto db = (dir / "r.sqlite").string();
  const auto command = rheo_binary() + " sweep -q --refine " + emulator + " --runs 2 --db " + db;
  const auto first = run_command(command);
  INFO(first.err);
  REQUIRE(first.exit_status == 0);
  CHECK_THAT(first.out, Contains("2 runs: 0 stored before, 2 stored now, 0 failed"));
  const auto written = dir / "r-refine-2-1.toml";
  CHECK_THAT(first.err, Contains("design written to " + written.string()));
  REQUIRE(std::filesystem::exists(written));
  // The very file `rheo emulator suggest` writes for the same emulator and seed.
  const auto suggested = dir / "suggested.toml";
  REQUIRE(run_command(rheo_binary() + " emulator suggest " + emulator + " --runs 2 --out " + suggested.string())
              .exit_status == 0);
  CHECK(slurp(written) == slurp(suggested));
  const auto rows = design_rows(slurp(written));
  const auto runs = runs_of(db);
  REQUIRE(runs.size() == 2);
  std::set<double> stored_mu, suggested_mu;
  for (const auto& [key, run] : runs) {
    // The refinement is named after the emulator's own design (its provenance).
    CHECK(run.parameters["sweep"]["name"] ==
          "refine " + nlohmann::json::parse(slurp(bundled()))["provenance"]["design"].get<std::string>());
    CHECK(run.parameters["sweep"]["design"] == "points");
    CHECK(run.parameters["numerics"]["seed"] == 1001);
    CHECK(run.parameters["cell"]["particles"] == 160);
    stored_mu.insert(run.parameters["material"]["mu"].get<double>());
  }
  for (const auto& row : rows) suggested_mu.insert(row.at("mu"));
  CHECK(stored_mu == suggested_mu);
  const auto again = run_command(command);
  INFO(again.err);
  REQUIRE(again.exit_status == 0);
  CHECK_THAT(again.out, Contains("2 runs: 2 stored before, 0 stored now"));
  CHECK(runs_of(db).size() == 2);
  const auto listed = run_command(rheo_binary() + " sweep --list --refine " + emulator + " --runs 2 --db " + db);
  CHECK_THAT(listed.out, Contains("stored") && !Contains(" no\n"));
}

TEST_CASE("rheo sweep wants exactly one of --design and --refine, and --refine at least one run of its grains") {
  const auto dir = fresh_dir("cli-sweep-refine-bad");
  const auto db = (dir / "s.sqlite").string();
  const auto design =
      write_file(dir / "d.toml", tiny_design("d", "design = \"points\"\ndem_seeds = [1]") + "[[point]]\nmu = 0.3\n");
  const auto neither = run_command(rheo_binary() + " sweep --db " + db);
  CHECK(neither.exit_status != 0);
  CHECK_THAT(neither.err, Contains("--design") && Contains("--refine"));
  const auto both = run_command(rheo_binary() + " sweep --design " + design.string() + " --refine " + bundled() +
                                " --runs 2 --db " + db);
  CHECK(both.exit_status != 0);
  CHECK_THAT(both.err, Contains("--design") && Contains("--refine") && Contains("excludes"));
  const auto zero = run_command(rheo_binary() + " sweep --refine " + bundled() + " --runs 0 --db " + db);
  CHECK(zero.exit_status != 0);
  CHECK_THAT(zero.err, Contains("--runs") && Contains("at least 1"));
  // The suggestion does not carry the grains: other grains than the emulator's are refused.
  const auto heavy = write_file(dir / "heavy.toml", "name = \"heavy\"\n[material]\ndensity = 2500.0\n");
  const auto other = run_command(rheo_binary() + " sweep --refine " + bundled() + " --runs 2 --material " +
                                 heavy.string() + " --db " + db);
  CHECK(other.exit_status != 0);
  CHECK_THAT(other.err,
             Contains("rho 1550 kg/m3") && Contains("--material " + heavy.string()) && Contains("rho 2500 kg/m3"));
  const auto no_runs = run_command(rheo_binary() + " sweep --refine " + bundled() + " --db " + db);
  CHECK(no_runs.exit_status != 0);
  CHECK_THAT(no_runs.err, Contains("--runs"));
  CHECK_FALSE(std::filesystem::exists(db));  // refused before the store was created
}
