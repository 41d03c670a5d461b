#pragma once
// A number for the JSON reports: NaN and ±inf (a summary of no samples, the SE of one) become an
// explicit null, since JSON has no such numbers.
#include <cmath>
#include <nlohmann/json.hpp>

namespace rheo::report {

inline nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace rheo::report
