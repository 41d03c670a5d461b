#pragma once
// Writer of rheo-forcelog/1. Numbers are written in the shortest form that reads back to the same
// double (std::to_chars), so file -> ForceLog -> file -> ForceLog is bit-identical.
#include <filesystem>
#include <ostream>
#include <string>

#include "forcelog/force_log.hpp"

namespace rheo::forcelog {

// Metadata is written in ForceLog::metadata order; `format`, `rig` and `sample_rate_hz` (and
// `material`, `moisture_pct`, `speed_source` when set) are added from the typed members when
// the metadata lacks them, and must agree with them when it has them. Columns follow
// ForceLog::columns (or the spec's order when empty); every column with data must be listed.
// A log that cannot be written faithfully is refused with std::invalid_argument.
void write_forcelog(const ForceLog& log, std::ostream& out);

// The shortest text that reads back as exactly v (std::to_chars): how generators write a number
// into a text field or a metadata value.
std::string number_text(double v);
// v as an acquisition records it, to a fixed number of decimals: the nearest double to that
// decimal, so that it prints back as written.
double recorded_value(double v, int decimals);
void write_forcelog(const ForceLog& log, const std::filesystem::path& file);

}  // namespace rheo::forcelog
