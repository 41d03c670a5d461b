#pragma once
// The reduction of a force-log file in one pass over its rows, without the whole log in memory:
// the reader hands the rows over a block at a time (forcelog::read_forcelog_rows) and only the
// rows of the segment at hand are kept. The result is the one reduce_log gives on the whole log
// (the same segments, windows and numbers, bit for bit); what the reduction cannot be given this
// way is a caller that needs the rows afterwards (visits_of): that one reads the whole log.
#include <filesystem>
#include <functional>

#include "forcelog/force_log.hpp"
#include "forcelog/read.hpp"
#include "profile/rig_profile.hpp"
#include "reduction/reduce.hpp"

namespace rheo::reduction {

struct StreamedReduction {
  forcelog::ForceLog header;  // metadata, columns and skip report; no rows
  LogReduction reduction;
};

// The rig profile of a log, chosen once its header is read (before any row).
using RigOfLog = std::function<profile::RigProfile(const forcelog::ForceLog& header)>;

// reduce_log(read_forcelog(file, read_options), rig_of(header), options), in one pass. Throws
// what either would throw (the reader's InputError at the bad row, the reduction's errors at the end).
StreamedReduction reduce_forcelog_file(const std::filesystem::path& file, const RigOfLog& rig_of,
                                       const ReduceOptions& options = {},
                                       const forcelog::ReadOptions& read_options = {});

}  // namespace rheo::reduction
