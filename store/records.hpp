#pragma once
// The record shapes of the run store, one definition each (bluesky event model: start,
// descriptor, sample blocks and events, stop; plus the derived records). Text fields named
// *_json hold a JSON document; the store checks that they parse. Every member has an initializer
// so that designated initializers (SimulationRecord{.kind = "dem", ...}) compile warning-free.
// A member added here needs its column in store/columns.hpp (a static_assert there says so).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rheo::store {

using RunId = std::int64_t;
using StreamId = std::int64_t;
using BlockId = std::int64_t;
using EventId = std::int64_t;
using ReductionId = std::int64_t;
using SimulationId = std::int64_t;
using FitId = std::int64_t;
using DiagnosisId = std::int64_t;

// Start record: everything needed to know what was run, on which rig, by which software.
struct RunStart {
  std::string rig{};             // profile id
  std::string profile_text{};    // exact bytes of the profile file at run time
  std::string profile_sha256{};  // of profile_text; computed by begin_run when empty
  std::string plan_text{};       // the test plan as run ("" for an imported log)
  std::string material{};
  std::optional<double> moisture_pct{};
  std::string operator_name{};
  std::string software_version{};      // core/version.hpp; filled by begin_run when empty
  std::string started_at{};            // ISO 8601; filled by begin_run when empty
  std::optional<std::int64_t> seed{};  // of a simulated rig or a simulation, if any
  std::string metadata_json = "{}";    // anything else (for an imported log: its metadata block)
  bool operator==(const RunStart&) const = default;
};

// How the samples of a stream are packed in a block's payload.
enum class SampleType : std::uint8_t {
  f64,   // IEEE 754 binary64, little endian, 8 bytes per sample
  i32,   // two's complement, little endian, 4 bytes per sample
  text,  // per sample: u32 little-endian byte length, then the bytes
};
std::string_view to_string(SampleType type);
std::optional<SampleType> sample_type_from_string(std::string_view name);

// Stream descriptor: one channel of a run.
struct StreamDescriptor {
  std::string name{};  // "Fn_N", "t_s", "phase"
  std::string unit{};  // "N", "s", "" for a dimensionless or text channel
  SampleType type = SampleType::f64;
  double rate_hz = 0;                   // nominal sample rate; 0 = irregular
  std::string calibration_json = "{}";  // how raw values became physical ones
  bool operator==(const StreamDescriptor&) const = default;
};

struct Stream {
  StreamId id = 0;
  RunId run = 0;
  int position = 0;  // order of add_stream within the run (0-based): the column order of a log
  StreamDescriptor descriptor;
  std::int64_t sample_count = 0;
  bool operator==(const Stream&) const = default;
};

struct BlockInfo {
  BlockId id = 0;
  std::int64_t first_sample = 0;
  std::int64_t row_count = 0;
  std::int64_t payload_bytes = 0;
  std::string written_at{};
  bool operator==(const BlockInfo&) const = default;
};

// Something that happened at a sample index: "speed_set", "phase", "steady", "note", "fault".
struct RunEvent {
  EventId id = 0;  // set by the store
  std::int64_t sample_index = 0;
  std::string kind{};
  std::string payload_json = "{}";
  std::string recorded_at{};  // filled by add_event when empty
  bool operator==(const RunEvent&) const = default;
};

enum class ExitStatus : std::uint8_t { success, failed, aborted };
std::string_view to_string(ExitStatus status);
std::optional<ExitStatus> exit_status_from_string(std::string_view name);

// Stop record: how the run ended.
struct RunStop {
  ExitStatus exit_status = ExitStatus::success;
  std::string reason{};
  std::string stopped_at{};  // filled by end_run when empty
  bool operator==(const RunStop&) const = default;
};

struct RunSummary {
  RunId id = 0;
  std::string rig{};
  std::string material{};
  std::optional<double> moisture_pct{};
  std::string started_at{};
  std::optional<RunStop> stop{};  // none: still running, or died before recovery
  int stream_count = 0;
  std::int64_t sample_count = 0;  // rows of the longest stream
};

// Where a derived record's input came from: a run of this store, or an outside log file.
struct InputRef {
  std::optional<RunId> run{};
  std::string log_source{};  // path of a force-log file
  std::string log_sha256{};  // of its bytes, when known
  bool operator==(const InputRef&) const = default;
};

// One visit of a reduction (reduction/visits.hpp): the axes as fields, the whole row as JSON
// (the object `rheo reduce --visits FILE.json` writes for it).
struct VisitRecord {
  std::int64_t log_index = 0;  // position of its log among the reduction's inputs
  std::string log_source{};
  double setpoint_rpm = 0;
  std::int64_t rep = 0;
  std::string leg = "single";  // "up", "down" or "single"
  std::int64_t visit_in_leg = 0;
  double t_begin_s = 0, t_end_s = 0, t_mid_s = 0, elapsed_s = 0;
  double strain = 0;
  double gamma_dot_per_s = 0, sigma_Pa = 0, tau_Pa = 0;
  std::optional<double> ratio{}, ratio_se{};
  std::string row_json = "{}";
  bool operator==(const VisitRecord&) const = default;
};

// Reduced points (reduction/): the table of τ, σ_n, τ/σ_n and γ̇ of one `rheo reduce`.
struct ReductionRecord {
  ReductionId id = 0;
  std::vector<InputRef> inputs{};
  std::string parameters_json = "{}";  // detector thresholds, tare policy, ...
  std::string points_json = "[]";      // the array `rheo reduce --json` writes
  std::vector<VisitRecord> visits{};   // in the order given (log order, then time)
  std::string software_version{};      // filled when empty
  std::string created_at{};            // filled when empty
  bool operator==(const ReductionRecord&) const = default;
};

// A simulation (sim/): kind ("dem", "bed_model", ...), its parameters, seed and result.
struct SimulationRecord {
  SimulationId id = 0;
  std::string kind{};
  std::string parameters_json = "{}";
  std::optional<std::int64_t> seed{};
  std::string result_json = "{}";
  std::optional<RunId> run{};      // the run it was made to predict, if any
  std::string profile_sha256{};    // rig profile used, if any
  std::string software_version{};  // filled when empty
  std::string created_at{};        // filled when empty
  bool operator==(const SimulationRecord&) const = default;
};

// A model fitted to reduced points and/or simulations.
struct FitRecord {
  FitId id = 0;
  std::string model{};
  std::optional<ReductionId> reduction{};
  std::optional<SimulationId> simulation{};
  std::string parameters_json = "{}";  // fitting options and starting values
  std::string result_json = "{}";      // fitted parameters, uncertainties, residuals
  std::string software_version{};
  std::string created_at{};
  bool operator==(const FitRecord&) const = default;
};

// A diagnosis: where a recording and the simulation disagree and which physics explains it.
struct DiagnosisRecord {
  DiagnosisId id = 0;
  std::optional<RunId> run{};
  std::optional<ReductionId> reduction{};
  std::optional<SimulationId> simulation{};
  std::optional<FitId> baseline_fit{};
  std::string parameters_json = "{}";
  std::string report_json = "{}";
  std::string software_version{};
  std::string created_at{};
  bool operator==(const DiagnosisRecord&) const = default;
};

}  // namespace rheo::store
