#pragma once
// The columns and metadata keys that rheo-forcelog/1 names (docs/reference/forcelog-csv-v1.md),
// in one place for the reader, the writer and the store import.
#include <array>
#include <optional>
#include <string_view>

#include "forcelog/force_log.hpp"

namespace rheo::forcelog {

inline constexpr std::string_view format_id = "rheo-forcelog/1";

struct ColumnSpec {
  std::string_view name;
  std::string_view unit;  // "" for phase and rep
  std::string_view meaning;
};

// Required columns, in the order the writer puts them when a log has no column order of its own.
inline constexpr std::array<ColumnSpec, 6> required_columns{{
    {"t_s", "s", "time since the first row; strictly increasing"},
    {"Fn_N", "N", "normal load-cell force, > 0 in compression"},
    {"Ft_N", "N", "tangential load-cell force at the moment arm"},
    {"delta_mm", "mm", "bed height"},
    {"n_rpm", "rpm", "rotational speed of the cell"},
    {"phase", "", "work, tare or idle"},
}};

// Optional columns the spec names. setpoint_rpm and rep have typed members of ForceLog; the
// others are checked to be finite numbers and kept, as text, in ForceLog::extra.
inline constexpr std::array<ColumnSpec, 6> optional_columns{{
    {"setpoint_rpm", "rpm", "speed setpoint"},
    {"drive_freq_hz", "Hz", "inverter output frequency"},
    {"drive_current_a", "A", "inverter output current"},
    {"temp_c", "degC", "temperature"},
    {"rh_pct", "%", "relative humidity"},
    {"rep", "", "repetition index, 1-based"},
}};

inline constexpr std::array<std::string_view, 3> required_keys{"format", "rig", "sample_rate_hz"};

std::optional<ColumnSpec> find_column_spec(std::string_view name);
std::string_view to_string(Phase phase);
std::optional<Phase> phase_from_string(std::string_view text);

// True when both logs hold the same metadata, columns and values, bit for bit (source and the
// skip report are not compared).
bool identical(const ForceLog& a, const ForceLog& b);

}  // namespace rheo::forcelog
