#pragma once
// What the run tests share: the simulated operator, who does what each prompt asks on the
// simulated rig (fills the cell, lifts or lowers the plate) and takes `seconds` of amplifier time to do it, and a
// short plan (two speeds, automatic tare) that completes in seconds at 50x.
#include <string>

#include "rig/simulated_rig.hpp"
#include "run/engine.hpp"

namespace rheo::testing {

class AutoOperator final : public run::Operator {
 public:
  explicit AutoOperator(rig::SimulatedRig& rig, double seconds = 3.0) : rig_(rig), seconds_(seconds) {}
  bool prompt_done(const run::Step& step, double elapsed_s, double) override {
    if (step.show_bed_height && step.rep != filled_rep_) {  // "fill the cell": a new bed, once
      filled_rep_ = step.rep;
      rig_.fill_cell();
    }
    if (step.plate_lifted) rig_.lift_plate();
    else rig_.lower_plate();
    ++prompts;
    return elapsed_s >= seconds_;
  }
  int prompts = 0;

 private:
  rig::SimulatedRig& rig_;
  double seconds_;
  int filled_rep_ = 0;
};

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
count = )" + std::to_string(repetitions) + "\n" + more_tables;
}

}  // namespace rheo::testing
