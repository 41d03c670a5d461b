#pragma once
// A test plan is data (bluesky's "plans are data"): a TOML file naming the material, the bed
// height, the speeds, the dwell and steady-state rules, the tare phase and the repetitions. It
// expands into a flat list of steps that the run engine executes and that can be checked without
// hardware (`rheo plan check`).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "profile/rig_profile.hpp"

namespace rheo::run {

enum class SpeedOrder { up, down, up_down };
enum class TareMode { prompt, automatic, none };

struct Plan {
  std::string name;
  std::string material;
  std::optional<double> moisture_pct;
  std::string operator_name;

  double bed_height_mm = 0;       // target δ, set by the operator before each repetition
  double bed_tolerance_mm = 0.1;  // the paper held δ to ±0.1 mm

  std::vector<double> speeds_rpm;  // as written; order applies on expansion
  SpeedOrder order = SpeedOrder::up;
  double ramp_timeout_s = 30;         // the drive must reach the setpoint within this
  std::optional<double> min_dwell_s;  // none: the profile's steady_state.min_dwell_s
  std::optional<double> max_dwell_s;  // none: the profile's steady_state.max_dwell_s
  double record_s = 30;               // recorded after steady state is reached
  bool stop_if_unsteady = false;      // at max_dwell without steady state: stop the run (else go on)

  TareMode tare = TareMode::prompt;
  double tare_record_s = 20;

  int repetitions = 3;
  double pause_between_repetitions_s = 0;

  // [faults] amplifier_link_lost: after the driver has reconnected and recorded the gap, go on
  // ("continue", the default) or stop the run ("stop"). A link that cannot be brought back
  // always stops the run.
  bool stop_on_amplifier_link_loss = false;

  std::string source_path;
  std::string toml_text;
};

enum class StepKind { prompt, dwell, pause };

struct Step {
  StepKind kind = StepKind::dwell;
  std::string phase;        // for dwell: "work" or "tare"
  double setpoint_rpm = 0;  // for dwell
  int rep = 1;
  std::string message;           // for prompt: what the operator must do; for pause: why
  bool show_bed_height = false;  // prompt: show live δ until it is within tolerance
  bool plate_lifted = false;     // state of the plate during this step
  double duration_s = 0;         // for pause
};

// Parses and validates; errors are InputError naming the file, line and key.
Plan parse_plan(std::string_view toml_text, const std::string& source_name);
Plan load_plan(const std::string& file);

// Checks a plan against a rig (speeds within the drive's range, bed height within the bed-height
// transducer, windows long enough for the rig's steady-state criterion). Returns the problems,
// each naming the plan key; empty = the plan can run on this rig.
std::vector<std::string> check_plan(const Plan& plan, const profile::RigProfile& rig);

// The whole plan as steps in execution order.
std::vector<Step> expand_plan(const Plan& plan);

double effective_min_dwell_s(const Plan& plan, const profile::RigProfile& rig);
double effective_max_dwell_s(const Plan& plan, const profile::RigProfile& rig);

}  // namespace rheo::run
