#pragma once
// Reading and writing an emulator file (rheo-emulator/1 JSON), with errors naming the file.
#include <fmt/format.h>

#include <fstream>
#include <string>

#include "emulator/emulator.hpp"

namespace rheo::app {

inline emulator::Emulator read_emulator(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the emulator", path));
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: not JSON: {}", path, e.what()));
  }
  return emulator::Emulator::from_json(j, path);
}

inline void write_emulator(const std::string& path, const emulator::Emulator& e) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << e.to_json().dump() << "\n";
  if (!out) throw std::runtime_error("error writing " + path);
}

}  // namespace rheo::app
