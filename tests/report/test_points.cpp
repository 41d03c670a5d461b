#include <catch2/catch.hpp>
#include <filesystem>
#include <sstream>

#include "examples/synthetic_rheometer.hpp"
#include "report/points.hpp"

using namespace rheo;

namespace {
reduction::Reduction two_levels() {
  const auto rig = profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
  examples::TestPlan plan;
  plan.speeds_rpm = {20, 200};
  plan.sample_rate_hz = 5;
  std::vector<forcelog::ForceLog> logs;
  for (double w : {10.0, 18.0}) {
    examples::PowderModel p;
    p.moisture_pct = w;
    logs.push_back(examples::generate_log(rig, p, {}, plan, "semolina"));
    logs.back().source = "w" + std::to_string(static_cast<int>(w)) + ".csv";
  }
  return reduction::reduce_logs(logs, {rig, rig});
}
}  // namespace

TEST_CASE("the JSON points carry every field the issue names, with the reduction's values") {
  const auto r = two_levels();
  const auto j = report::points_json(r);
  REQUIRE(j.is_array());
  REQUIRE(j.size() == 4);
  for (const char* key : {"material", "moisture_pct", "setpoint_rpm", "gamma_dot_per_s", "tau_Pa", "sigma_Pa", "ratio",
                          "tau_sd_Pa", "sigma_sd_Pa", "ratio_sd", "n_reps", "tau_ci95_Pa", "steady_s", "tare_Fn_N",
                          "tare_Ft_N", "anova_p_tau", "anova_p_ratio"})
    CHECK(j[0].contains(key));
  const auto& p = r.logs[1].points[1];
  CHECK(j[3]["source"] == "w18.csv");
  CHECK(j[3]["moisture_pct"] == 18.0);
  CHECK(j[3]["setpoint_rpm"] == 200.0);
  CHECK(j[3]["tau_Pa"].get<double>() == p.tau_Pa.mean);
  CHECK(j[3]["tau_ci95_Pa"].get<double>() == *p.tau_Pa.ci95_half);
  CHECK(j[3]["n_reps"] == 3);
  CHECK(j[3]["anova_p_ratio"].get<double>() == *p.anova_p_ratio);
  CHECK(j[3]["equation"] == "Eq. 1");
}

TEST_CASE("undefined statistics are null in JSON and empty in CSV, never a made-up number") {
  const auto rig = profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
  examples::TestPlan plan;
  plan.speeds_rpm = {50};
  plan.repetitions = 1;
  const auto r = reduction::reduce_logs({examples::generate_log(rig, {}, {}, plan, "semolina")}, {rig});
  const auto j = report::points_json(r);
  REQUIRE(j.size() == 1);
  CHECK(j[0]["n_reps"] == 1);
  CHECK(j[0]["tau_sd_Pa"].is_null());
  CHECK(j[0]["tau_ci95_Pa"].is_null());
  CHECK(j[0]["anova_p_tau"].is_null());
  std::ostringstream csv;
  report::write_points_csv(r, csv);
  std::string header, row;
  std::istringstream lines(csv.str());
  std::getline(lines, header);
  std::getline(lines, row);
  CHECK(header.rfind("source,rig,material,moisture_pct,setpoint_rpm,gamma_dot_per_s,", 0) == 0);
  CHECK(std::count(header.begin(), header.end(), ',') == std::count(row.begin(), row.end(), ','));
  CHECK(row.find(",50,") != std::string::npos);
  CHECK(row.find(",,") != std::string::npos);  // the empty SDs
}
