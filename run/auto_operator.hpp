#pragma once
// The simulated operator of a dry run: does what each prompt asks on the simulated rig and takes
// `seconds_per_prompt` of amplifier time to do it (the plate settling shows in the log as idle).
// At the "fill the cell" prompt (the one that shows δ) it fills the cell afresh, once per
// repetition: the plant draws that fill's bed (plant::FillScatter), so repetitions differ as on a
// real rig. `rheo dryrun` and the run tests use this one.
#include "rig/simulated_rig.hpp"
#include "run/engine.hpp"

namespace rheo::run {

class AutoOperator final : public Operator {
 public:
  explicit AutoOperator(rig::SimulatedRig& rig, double seconds_per_prompt = 5.0)
      : rig_(rig), seconds_per_prompt_(seconds_per_prompt) {}
  bool prompt_done(const Step& step, double elapsed_s, double bed_height_mm) override;
  // How many times a prompt asked (once per block while a prompt is open).
  int prompts_seen() const { return prompts_seen_; }

 private:
  rig::SimulatedRig& rig_;
  double seconds_per_prompt_;
  int filled_rep_ = 0;
  int prompts_seen_ = 0;
};

}  // namespace rheo::run
