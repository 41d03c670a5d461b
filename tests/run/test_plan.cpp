#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.hpp"
#include "run/engine.hpp"
#include "run/plan.hpp"

using namespace rheo;
using Catch::Matchers::Contains;

namespace {
const char* kPlan = R"([plan]
name = "t"
material = "semolina"
moisture_pct = 12.5
[bed]
height_mm = 3.0
[speeds]
rpm = [50, 5, 20]
order = "up"
record_s = 20
[tare]
mode = "prompt"
record_s = 15
[repetitions]
count = 2
)";

std::string replaced(const std::string& from, const std::string& to) {
  std::string text = kPlan;
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    run::parse_plan(text, "plan.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

profile::RigProfile rig() {
  return profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
}
}  // namespace

TEST_CASE("a plan expands into prompts and dwells: speeds sorted up, tare at each, per repetition") {
  const auto plan = run::parse_plan(kPlan, "plan.toml");
  CHECK(plan.moisture_pct == 12.5);
  const auto steps = run::expand_plan(plan);
  // Per repetition: 1 bed prompt + 3 work dwells + 1 lift prompt + 3 tare dwells.
  REQUIRE(steps.size() == 16);
  CHECK(steps[0].kind == run::StepKind::prompt);
  CHECK(steps[0].show_bed_height);
  CHECK_THAT(steps[0].message, Contains("3.00 ± 0.10 mm"));
  CHECK(steps[1].setpoint_rpm == 5);
  CHECK(steps[2].setpoint_rpm == 20);
  CHECK(steps[3].setpoint_rpm == 50);
  CHECK(steps[3].phase == "work");
  CHECK(steps[4].plate_lifted);
  CHECK(steps[5].phase == "tare");
  CHECK(steps[5].plate_lifted);
  CHECK(steps[8].rep == 2);
}

TEST_CASE("up-down order visits the top speed once") {
  const auto plan = run::parse_plan(replaced("order = \"up\"", "order = \"up-down\""), "plan.toml");
  const auto steps = run::expand_plan(plan);
  std::vector<double> work;
  for (const auto& s : steps)
    if (s.phase == "work" && s.rep == 1) work.push_back(s.setpoint_rpm);
  CHECK(work == std::vector<double>{5, 20, 50, 20, 5});
}

TEST_CASE("plan errors name the file, the line and the key") {
  CHECK(error_of(replaced("height_mm = 3.0", "height_mm = -3.0")) ==
        "plan.toml:6: 'bed.height_mm': expected a positive number, got -3");
  CHECK(error_of(replaced("order = \"up\"", "order = \"sideways\"")) ==
        "plan.toml:9: 'speeds.order': expected \"up\", \"down\" or \"up-down\", got \"sideways\"");
  CHECK(error_of(replaced("rpm = [50, 5, 20]", "rpm = [50, \"fast\"]")) ==
        "plan.toml:8: 'speeds.rpm': expected a non-empty array of numbers");
  CHECK(error_of(replaced("count = 2", "count = 2.5")) ==
        "plan.toml:15: 'repetitions.count': expected a whole number from 1 to 100, got 2.5");
  CHECK_THAT(error_of(replaced("[tare]\nmode = \"prompt\"\nrecord_s = 15\n", "")),
             Contains("'tare': missing table [tare]"));
  // A misspelt key or table is named, with what the table may hold.
  CHECK(error_of(replaced("record_s = 20", "recrod_s = 20")) ==
        "plan.toml:10: 'speeds.recrod_s': unknown key; [speeds] has if_unsteady, max_dwell_s, min_dwell_s, order, "
        "ramp_timeout_s, record_s, rpm");
  CHECK_THAT(error_of(std::string(kPlan) + "[fault]\namplifier_link_lost = \"stop\"\n"),
             Contains("plan.toml:16: 'fault': unknown table; a plan has [bed], [faults], [plan], [repetitions]"));
  CHECK(error_of(std::string(kPlan) + "[faults]\namplifier_link_lost = \"retry\"\n") ==
        "plan.toml:17: 'faults.amplifier_link_lost': expected \"continue\" or \"stop\", got \"retry\"");
}

TEST_CASE("[faults] amplifier_link_lost says whether a run goes on after a reconnect") {
  CHECK_FALSE(run::parse_plan(kPlan, "plan.toml").stop_on_amplifier_link_loss);
  CHECK(run::parse_plan(std::string(kPlan) + "[faults]\namplifier_link_lost = \"stop\"\n", "plan.toml")
            .stop_on_amplifier_link_loss);
  CHECK_FALSE(run::parse_plan(std::string(kPlan) + "[faults]\namplifier_link_lost = \"continue\"\n", "plan.toml")
                  .stop_on_amplifier_link_loss);
}

TEST_CASE("a plan is checked against the rig without hardware") {
  const auto r = rig();
  CHECK(run::check_plan(run::parse_plan(kPlan, "plan.toml"), r).empty());
  auto problems = run::check_plan(run::parse_plan(replaced("rpm = [50, 5, 20]", "rpm = [50, 2, 400]"), "plan.toml"), r);
  REQUIRE(problems.size() >= 2);
  CHECK_THAT(problems[0], Contains("'speeds.rpm': 2 rpm is outside the rig's 5-300 rpm"));
  CHECK_THAT(problems[1], Contains("'speeds.rpm': 400 rpm is outside the rig's 5-300 rpm"));
  problems = run::check_plan(run::parse_plan(replaced("record_s = 20", "record_s = 5"), "plan.toml"), r);
  REQUIRE(problems.size() == 1);
  CHECK_THAT(problems[0], Contains("'speeds.record_s': 5 s is shorter than the rig's steady-state window of 10 s"));
  problems = run::check_plan(run::parse_plan(replaced("height_mm = 3.0", "height_mm = 9.95"), "plan.toml"), r);
  REQUIRE(problems.size() == 1);
  CHECK_THAT(problems[0], Contains("beyond the bed-height transducer's 10 mm"));
}

TEST_CASE("the bundled plan fits the default rig") {
  const auto plan = run::load_plan(std::string(RHEO_SOURCE_DIR) + "/plans/semolina-12-speeds.toml");
  CHECK(run::check_plan(plan, rig()).empty());
  CHECK(run::expand_plan(plan).size() == 3 * (1 + 12 + 1 + 12));
}

TEST_CASE("a plan that may not fit on the disk is said before it runs") {
  const auto rig = profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
  const auto plan = run::parse_plan(kPlan, "plan.toml");
  // 3 speeds x (work + tare) x 2 repetitions = 12 dwells of at most 120 + 30 + 20 s at 50 Hz, 220 B a row:
  const double needed = 12 * (120.0 + 30 + 20) * 50 * 220;  // 22.44 MB
  CHECK_FALSE(run::disk_space_warning(plan, rig, "out/x.sqlite", static_cast<std::uintmax_t>(needed) + 1));
  const auto warning = run::disk_space_warning(plan, rig, "out/x.sqlite", 5'000'000);
  REQUIRE(warning);
  CHECK(*warning ==
        "only 5.0 MB free where the store is (out/x.sqlite); the plan may record up to 22.4 MB. The run "
        "stops cleanly if the disk fills, but free space first");
}
