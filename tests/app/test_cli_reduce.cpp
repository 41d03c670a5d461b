// `rheo reduce` and `rheo profile` as a user runs them: exit status, standard output, messages.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "run_command.hpp"

using namespace rheo::test;
using Catch::Matchers::Contains;

TEST_CASE("rheo reduce --json - writes the points of the bundled example to standard output") {
  const auto r = run_command(rheo_binary() + " reduce " + source_path("examples/semolina-14pct.csv") + " --json -");
  REQUIRE(r.exit_status == 0);
  const auto points = nlohmann::json::parse(r.out);
  REQUIRE(points.size() == 12);
  CHECK(points[0]["setpoint_rpm"] == 5.0);
  CHECK(points[11]["setpoint_rpm"] == 300.0);
  CHECK(points[11]["n_reps"] == 3);
  // Eq. 4 at 300 rpm on a ~3.3 mm bed: π·95·5/3.27 ≈ 456 s⁻¹.
  CHECK(points[11]["gamma_dot_per_s"].get<double>() == Approx(456).epsilon(0.01));
  CHECK_THAT(r.err, Contains("n_rpm"));  // the table went to standard error
}

TEST_CASE("rheo reduce of several moisture levels writes CSV, a figure and an ANOVA p-value") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-reduce";
  std::filesystem::create_directories(dir);
  const auto r = run_command(rheo_binary() + " reduce " + source_path("examples/semolina-10pct.csv") + " " +
                             source_path("examples/semolina-18pct.csv") + " --csv " + (dir / "points.csv").string() +
                             " --plot " + (dir / "fig").string());
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Contains("10 % moisture"));
  CHECK(std::filesystem::file_size(dir / "fig.png") > 1000);
  CHECK(std::filesystem::file_size(dir / "fig.svg") > 1000);
  const auto csv = slurp(dir / "points.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 25);
}

TEST_CASE("rheo reduce gives the same points in one pass over each log as with the logs read whole") {
  // Without --visits or --db each log is reduced as its rows stream past (reduction/stream.hpp);
  // with --visits the logs are read whole first. Two logs, so the ANOVA across them is compared too.
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-reduce";
  std::filesystem::create_directories(dir);
  const std::string logs =
      " " + source_path("examples/semolina-10pct.csv") + " " + source_path("examples/semolina-18pct.csv");
  const auto streamed = run_command(rheo_binary() + " reduce" + logs + " --json " + (dir / "streamed.json").string());
  REQUIRE(streamed.exit_status == 0);
  const auto whole = run_command(rheo_binary() + " reduce" + logs + " --json " + (dir / "whole.json").string() +
                                 " --visits " + (dir / "whole-visits.csv").string());
  REQUIRE(whole.exit_status == 0);
  const auto a = nlohmann::json::parse(slurp(dir / "streamed.json"));
  const auto b = nlohmann::json::parse(slurp(dir / "whole.json"));
  REQUIRE(a.size() == 24);
  CHECK(a == b);
  std::size_t with_p = 0;
  for (const auto& p : a) with_p += p.contains("anova_p_ratio") && p["anova_p_ratio"].is_number();
  CHECK(with_p == 24);
}

TEST_CASE("rheo reduce --visits writes one row per steady window as JSON or CSV, and --db stores them") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-reduce-visits";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto r = run_command(rheo_binary() + " reduce " + source_path("examples/semolina-14pct.csv") + " --visits " +
                             (dir / "visits.json").string() + " --db " + (dir / "rheo.sqlite").string() + " -q");
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.err, Contains("stored reduction 1 (36 visits)"));
  const auto visits = nlohmann::json::parse(slurp(dir / "visits.json"));
  REQUIRE(visits.size() == 36);  // 12 speeds, 3 repetitions, one way up each
  double last_strain = -1, last_t = -1;
  for (const auto& v : visits) {
    CHECK(v["leg"] == "up");
    CHECK(v["t_mid_s"].get<double>() > last_t);
    CHECK(v["strain"].get<double>() > last_strain);  // strain only grows
    CHECK(v["drive_freq_hz_mean"].is_number());
    CHECK(v["ratio_se"].get<double>() > 0);
    last_t = v["t_mid_s"].get<double>();
    last_strain = v["strain"].get<double>();
  }
  CHECK(visits[0]["rep"] == 1);
  CHECK(visits[12]["rep"] == 2);
  CHECK(visits[12]["tare_before_rep"] == 1);

  const auto csv = run_command(rheo_binary() + " reduce " + source_path("examples/semolina-14pct.csv") + " --visits -");
  REQUIRE(csv.exit_status == 0);
  CHECK(std::count(csv.out.begin(), csv.out.end(), '\n') == 37);
  CHECK(csv.out.rfind("log,log_index,moisture_pct,setpoint_rpm,rep,leg,", 0) == 0);
  CHECK_THAT(csv.err, Contains("n_rpm"));  // the table went to standard error
}

TEST_CASE("rheo reduce names the file and line of a bad log and exits non-zero") {
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-reduce";
  std::filesystem::create_directories(dir);
  const auto bad = dir / "bad.csv";
  {
    std::ifstream in(source_path("examples/semolina-14pct.csv"));
    std::ofstream out(bad);
    std::string line;
    for (int i = 1; std::getline(in, line) && i <= 40; ++i)
      out << (i == 20 ? "1.9,abc,0.3,3,5,work,5,1,0" : line) << "\n";
  }
  const auto r = run_command(rheo_binary() + " reduce " + bad.string());
  CHECK(r.exit_status == 1);
  CHECK_THAT(r.err, Contains("bad.csv:20") && Contains("Fn_N"));
  CHECK(r.out.empty());
}

TEST_CASE("rheo profile check accepts the bundled rigs and names the key of a broken one") {
  CHECK(run_command(rheo_binary() + " profile check opalinski-2016").exit_status == 0);
  const auto shown =
      run_command(rheo_binary() + " profile show " + source_path("hw-profiles/hypothetical-wide-cell.toml"));
  CHECK(shown.exit_status == 0);
  CHECK_THAT(shown.out, Contains("R_o 75 mm") && Contains("(hypothetical)"));
  const auto dir = std::filesystem::path(RHEO_BINARY_DIR) / "test-output" / "cli-profile";
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir / "broken.toml");
    out << slurp(source_path("hw-profiles/opalinski-2016.toml"))
               .replace(slurp(source_path("hw-profiles/opalinski-2016.toml")).find("moment_arm_mm = 175.0"), 21,
                        "moment_arm_mm = -175");
  }
  const auto r = run_command(rheo_binary() + " profile check " + (dir / "broken.toml").string());
  CHECK(r.exit_status == 1);
  CHECK_THAT(r.err, Contains("broken.toml:17: 'geometry.moment_arm_mm': expected a positive number, got -175"));
}
