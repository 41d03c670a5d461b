#pragma once
// A rig profile: every constant of one physical rheometer (geometry, transducers and their wiring,
// amplifier and drive settings, steady-state thresholds). Loaded from hw-profiles/<id>.toml; no rig
// constant lives in code.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rheo::profile {

struct Geometry {
  double outer_radius_mm = 0;   // R_o
  double inner_radius_mm = 0;   // R_i
  double mean_diameter_mm = 0;  // d in Eq. 4 (u = π d n)
  double annulus_depth_mm = 0;
  double moment_arm_mm = 0;   // L in Eq. 3
  double plate_weight_N = 0;  // W in Eqs. 1-2
};

enum class Parity { none, even, odd };

struct SerialLink {
  std::string port;  // "/dev/ttyS0", "tcp:HOST:PORT", or a pty path
  unsigned baud = 9600;
  unsigned data_bits = 8;
  Parity parity = Parity::even;
  unsigned stop_bits = 1;
};

enum class Bridge { full, half, quarter };

// One transducer on one amplifier channel. physical = nominal_value * (reading_mV_per_V -
// zero_mV_per_V) / sensitivity_mV_per_V: the linear calibration of a bridge transducer.
struct Channel {
  std::string role;           // "normal_force", "tangential_force", "bed_height"
  std::string transducer;     // "HBM U9B 200 N"
  int amplifier_channel = 0;  // SPIDER8 channel 0..7 (+10 per chained device)
  Bridge bridge = Bridge::full;
  double range_mV_per_V = 3;        // amplifier measuring range
  double nominal_value = 0;         // rated force or displacement, in `unit`
  std::string unit;                 // "N" or "mm"
  double sensitivity_mV_per_V = 0;  // output at nominal_value (calibration certificate)
  double zero_mV_per_V = 0;         // output at zero load
  double accuracy_class_pct = 0;    // e.g. 0.5 for class 0.5
};

struct Amplifier {
  std::string model;               // "HBM SPIDER8"
  SerialLink link;                 // power-on settings (9600 8E1 always works)
  unsigned operating_baud = 9600;  // switched to with BDR after EST?
  double sample_rate_hz = 50;
  std::string filter = "bessel";  // "mean", "butterworth", "bessel"
  double filter_cutoff_hz = 5;
  // Overrides of the amplifier's unverified protocol assumptions (daq/spider8/assumptions.hpp),
  // [amplifier.assumptions] name = number; the driver names the key of an unknown one.
  std::map<std::string, double> assumptions;
};

struct Drive {
  std::string model;  // "Lenze 8200 vector"
  SerialLink link;
  int address = 1;  // LECOM C0009
  int motor_pole_pairs = 2;
  double rated_slip_rpm = 0;       // motor-shaft slip at rated torque
  double rated_torque_Nm = 0;      // motor-shaft rated torque (slip model)
  double gear_ratio = 1;           // motor rpm / cell rpm (i on the nameplate)
  double max_frequency_hz = 50;    // C0011
  double accel_time_s = 1;         // C0012
  double decel_time_s = 1;         // C0013
  bool slip_compensation = false;  // drive compensates slip (C0021 set) or host estimates it
  double comm_timeout_ms = 100;    // reply timeout per telegram
  unsigned retries = 2;
  double watchdog_s = 0;             // communication monitoring on the drive; 0 = off
  std::map<std::string, int> codes;  // overrides of the LECOM code table, name -> code number
};

struct Speed {
  double resolution_rpm = 1;  // setpoints closer than this are the same setpoint
  double min_rpm = 5;
  double max_rpm = 300;
};

// Objective steady-state criterion over a trailing window (reduction and live runs alike):
// the window is steady when, for each of F_n and F_t, the scatter about the least-squares line is
// below max(max_sd_N, max_sd_rel * |mean|), and the line's drift across the window is not both
// above the floor max(max_drift_N, max_drift_rel * |mean|) and significant against the noise,
// |slope| > drift_z * SE(slope) with the SE corrected for the residuals' lag-1 autocorrelation.
struct SteadyState {
  double window_s = 10;
  double max_drift_N = 0.05;
  double max_drift_rel = 0.01;
  double drift_z = 4.0;  // 0: any drift above the floor is unsteady (the fixed threshold of old)
  double max_sd_N = 0.10;
  double max_sd_rel = 0.02;
  double min_dwell_s = 20;   // never call a segment steady before this
  double max_dwell_s = 120;  // a live run gives up (and says so) after this
};

struct RigProfile {
  std::string id;  // file name without extension
  std::string name;
  std::string reference;  // where the numbers come from
  bool hypothetical = false;
  Geometry geometry;
  Amplifier amplifier;
  Channel normal_force;
  Channel tangential_force;
  Channel bed_height;
  Drive drive;
  Speed speed;
  SteadyState steady_state;

  std::string source_path;  // file it was loaded from
  std::string toml_text;    // exact bytes of the file (the snapshot stored with a run)
  std::string sha256;       // of toml_text

  const Channel& channel(std::string_view role) const;
};

// Parses and validates; every error is an InputError naming the file, the key and what was expected.
RigProfile parse_profile(std::string_view toml_text, const std::string& source_name);
RigProfile load_profile(const std::filesystem::path& file);

// The directories searched for "<id>.toml": $RHEO_PROFILE_PATH (colon-separated), then the
// hw-profiles/ folder of the source tree, then the installed data directory.
std::vector<std::filesystem::path> profile_search_path();
std::optional<std::filesystem::path> find_profile(std::string_view rig_id);
// Loads a profile given either a file path or a rig id.
RigProfile resolve_profile(const std::string& file_or_id);

std::string_view to_string(Parity parity);
std::string_view to_string(Bridge bridge);

}  // namespace rheo::profile
