#include "run/auto_operator.hpp"

namespace rheo::run {

bool AutoOperator::prompt_done(const Step& step, double elapsed_s, double /*bed_height_mm*/) {
  if (step.show_bed_height && step.rep != filled_rep_) {  // "fill the cell": a new bed, once
    filled_rep_ = step.rep;
    rig_.fill_cell();
  }
  if (step.plate_lifted)
    rig_.lift_plate();
  else
    rig_.lower_plate();
  ++prompts_seen_;
  return elapsed_s >= seconds_per_prompt_;
}

}  // namespace rheo::run
