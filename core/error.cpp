#include "core/error.hpp"

namespace rheo {

std::string format_location(const InputLocation& where) {
  std::string text = where.file.empty() ? std::string("<input>") : where.file;
  if (where.line > 0) text += ":" + std::to_string(where.line);
  if (!where.field.empty()) text += ": '" + where.field + "'";
  return text;
}

InputError::InputError(InputLocation where, const std::string& problem)
    : std::runtime_error(format_location(where) + ": " + problem), where_(std::move(where)), problem_(problem) {}

}  // namespace rheo
