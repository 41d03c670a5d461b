#pragma once
// `rheo store merge A B ... --into F`: the simulation records of several stores (the shards of a
// sweep run as separate jobs, one per node or per array task) copied into one. A run already in
// F, or met earlier in the merge, is not copied twice: DEM runs are the same when their
// run_identity is (sweep/plan.hpp), other simulations when every stored field but the id and
// the time stamp is. Each source is copied in one transaction: all of it or none.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "store/store.hpp"

namespace rheo::sweep {

struct MergedSource {
  std::string file;
  std::size_t copied = 0, duplicates = 0;
};

// Refuses (before copying anything) a source that is F itself, that does not exist, or that holds
// records merge cannot carry over yet: runs, reductions, fits, diagnoses (their links to other
// records would have to be renumbered), or simulations linked to a run.
std::vector<MergedSource> merge_simulations(const std::vector<std::filesystem::path>& sources, store::Store& into);

}  // namespace rheo::sweep
