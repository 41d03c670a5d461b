#pragma once
// The pre-fast-path force-log reader (see reference_reader.cpp), for equivalence tests.
#include <filesystem>
#include <istream>
#include <string>

#include "forcelog/read.hpp"

namespace rheo::forcelog::reference {

ForceLog read_forcelog(const std::filesystem::path& file, const ReadOptions& options = {});
ForceLog read_forcelog(std::istream& in, const std::string& source_name, const ReadOptions& options = {});

}  // namespace rheo::forcelog::reference
