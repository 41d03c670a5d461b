#include "sweep/merge.hpp"

#include <fmt/format.h>

#include <set>
#include <system_error>

#include "sweep/plan.hpp"

namespace rheo::sweep {
namespace {

std::string identity_of(const store::SimulationRecord& r) {
  auto identity = stored_run_identity(r.kind, r.parameters_json, r.result_json);
  if (!identity.empty()) return "dem\n" + identity;
  return fmt::format("other\n{}\n{}\n{}\n{}\n{}\n{}", r.kind, r.parameters_json, r.seed ? *r.seed : -1, r.result_json,
                     r.profile_sha256, r.software_version);
}

}  // namespace

std::vector<MergedSource> merge_simulations(const std::vector<std::filesystem::path>& sources, store::Store& into) {
  std::vector<store::Store> opened;
  for (const auto& file : sources) {
    std::error_code ec;
    if (std::filesystem::equivalent(file, into.file(), ec))
      throw store::StoreError(file.string(), "is the store merged into; name each source once and --into another file");
    auto source = store::Store::open(file, {.sync_full = true, .must_exist = true, .read_only = true});
    const auto c = source.counts();
    if (c.runs + c.reductions + c.fits + c.diagnoses > 0)
      throw store::StoreError(file.string(),
                              fmt::format("holds {} run(s), {} reduction(s), {} fit(s) and {} diagnosis record(s); "
                                          "merge copies simulations only (export runs with `rheo export` and import "
                                          "them with `rheo import`)",
                                          c.runs, c.reductions, c.fits, c.diagnoses));
    opened.push_back(std::move(source));
  }
  std::set<std::string> present;
  for (const auto id : into.list_simulations()) present.insert(identity_of(into.simulation(id)));

  std::vector<MergedSource> report;
  for (auto& source : opened) {
    MergedSource m{source.file().string()};
    std::vector<store::SimulationRecord> records;
    for (const auto id : source.list_simulations()) {
      auto record = source.simulation(id);
      if (record.run)
        throw store::StoreError(
            m.file, fmt::format("simulation {} is linked to run {}, which merge cannot carry over", id, *record.run));
      records.push_back(std::move(record));
    }
    store::Store::Transaction transaction(into);
    for (auto& record : records) {
      if (!present.insert(identity_of(record)).second) {
        ++m.duplicates;
        continue;
      }
      record.id = 0;  // created_at and software_version are kept: they say when and by what it was made
      into.add_simulation(record);
      ++m.copied;
    }
    transaction.commit();
    report.push_back(m);
  }
  return report;
}

}  // namespace rheo::sweep
