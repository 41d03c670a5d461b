#pragma once
// What the run tests share: a short plan (two speeds, automatic tare) that completes in seconds at
// 50x. The simulated operator they run it with is the product's (run/auto_operator.hpp).
#include <string>

namespace rheo::testing {

// Seconds of amplifier time the tests' operator takes per prompt (the dry run's takes 5).
inline constexpr double test_prompt_s = 3.0;

inline std::string short_plan_toml(int repetitions, const std::string& more_tables = "") {
  return R"([plan]
material = "semolina"
moisture_pct = 14.0
[bed]
height_mm = 3.0
[speeds]
rpm = [30, 150]
min_dwell_s = 12
max_dwell_s = 90
record_s = 12
[tare]
mode = "automatic"
record_s = 12
[repetitions]
count = )" +
         std::to_string(repetitions) + "\n" + more_tables;
}

}  // namespace rheo::testing
