#include "store/forcelog_io.hpp"

#include <algorithm>
#include <charconv>
#include <nlohmann/json.hpp>
#include <span>

#include "core/error.hpp"
#include "forcelog/columns.hpp"
#include "forcelog/detail/numbers.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::store {
namespace {

using forcelog::ForceLog;
using nlohmann::json;

constexpr const char* imported_marker = "rheo-forcelog/1 import";

StreamDescriptor descriptor_for(const std::string& column, double rate_hz) {
  StreamDescriptor d;
  d.name = column;
  d.rate_hz = rate_hz;
  d.calibration_json = R"({"applied": "before import: the log holds physical values"})";
  const auto spec = forcelog::find_column_spec(column);
  d.unit = spec ? std::string(spec->unit) : "";
  // phase is stored as its text; every other column without a typed member keeps its exact text.
  d.type = SampleType::text;
  if (column == "rep") {
    d.type = SampleType::i32;
  }
  if (column == "t_s" || column == "Fn_N" || column == "Ft_N" || column == "delta_mm" || column == "n_rpm" ||
      column == "setpoint_rpm") {
    d.type = SampleType::f64;
  }
  return d;
}

const std::vector<double>* numbers_of(const ForceLog& log, const std::string& column) {
  if (column == "t_s") {
    return &log.t_s;
  }
  if (column == "Fn_N") {
    return &log.Fn_N;
  }
  if (column == "Ft_N") {
    return &log.Ft_N;
  }
  if (column == "delta_mm") {
    return &log.delta_mm;
  }
  if (column == "n_rpm") {
    return &log.n_rpm;
  }
  if (column == "setpoint_rpm") {
    return &log.setpoint_rpm;
  }
  return nullptr;
}

std::vector<double>* numbers_of(ForceLog& log, const std::string& column) {
  return const_cast<std::vector<double>*>(numbers_of(static_cast<const ForceLog&>(log), column));
}

const forcelog::TextColumn* extra_of(const ForceLog& log, const std::string& column) {
  for (const auto& [name, values] : log.extra) {
    if (name == column) {
      return &values;
    }
  }
  return nullptr;
}

}  // namespace

RunId import_forcelog(Store& store, const ForceLog& log, const ImportOptions& options) {
  const auto profile_file = profile::find_profile(log.rig);
  if (!profile_file) {
    throw InputError({log.source, 0, "rig"}, "unknown rig '" + log.rig + "': no profile to snapshot");
  }
  const auto rig = profile::load_profile(*profile_file);
  if (options.rows_per_block == 0) {
    throw std::invalid_argument("import_forcelog: rows_per_block must be positive");
  }
  std::vector<std::string> columns = log.columns;
  if (columns.empty()) {
    throw InputError({log.source, 0, ""}, "the log has no column list to import");
  }

  json metadata = json::array();
  for (const auto& [key, value] : log.metadata) {
    metadata.push_back({key, value});
  }
  const std::string imported_at = utc_now_iso8601();
  json run_metadata = {{"origin", imported_marker},
                       {"source", log.source},
                       {"imported_at", imported_at},
                       {"metadata", metadata},
                       {"speed_is_measured", log.speed_is_measured}};

  RunStart start;
  start.rig = log.rig;
  start.profile_text = rig.toml_text;
  start.profile_sha256 = rig.sha256;
  start.plan_text = options.plan_text;
  start.material = log.material;
  start.moisture_pct = log.moisture_pct;
  if (const auto* op = log.find_metadata("operator")) {
    start.operator_name = *op;
  }
  // The log's own start time when it has one; otherwise the import time, and the metadata says so.
  if (const auto* at = log.find_metadata("started_at")) {
    start.started_at = *at;
  } else {
    start.started_at = imported_at, run_metadata["started_at_is_import_time"] = true;
  }
  start.metadata_json = run_metadata.dump();

  const std::size_t rows = log.rows();
  Store::Transaction tx(store);
  const RunId run = store.begin_run(start);
  for (const auto& column : columns) {
    const StreamId stream = store.add_stream(run, descriptor_for(column, log.sample_rate_hz));
    for (std::size_t first = 0; first < rows; first += options.rows_per_block) {
      const std::size_t n = std::min(options.rows_per_block, rows - first);
      const auto at = static_cast<std::int64_t>(first);
      if (const auto* numbers = numbers_of(log, column)) {
        if (numbers->size() != rows) {
          throw InputError({log.source, 0, column}, "column has a different row count from t_s");
        }
        store.append_block(stream, at, std::span<const double>(numbers->data() + first, n));
      } else if (column == "rep") {
        if (log.rep.size() != rows) {
          throw InputError({log.source, 0, column}, "column has a different row count from t_s");
        }
        store.append_block(stream, at, std::span<const std::int32_t>(log.rep.data() + first, n));
      } else if (column == "phase") {
        std::vector<std::string> text;
        text.reserve(n);
        for (std::size_t i = first; i < first + n; ++i) {
          text.emplace_back(forcelog::to_string(log.phase.at(i)));
        }
        store.append_block(stream, at, std::span<const std::string>(text));
      } else {
        const auto* values = extra_of(log, column);
        if (values == nullptr || values->size() != rows) {
          throw InputError({log.source, 0, column}, "column listed without a full set of values");
        }
        const std::vector<std::string> text(values->begin() + static_cast<std::ptrdiff_t>(first),
                                            values->begin() + static_cast<std::ptrdiff_t>(first + n));
        store.append_block(stream, at, std::span<const std::string>(text));
      }
    }
  }
  for (std::size_t i = 0; i < log.phase.size(); ++i) {
    if (i == 0 || log.phase[i] != log.phase[i - 1]) {
      store.add_event(run, {0, static_cast<std::int64_t>(i), "phase",
                            json{{"phase", forcelog::to_string(log.phase[i])}, {"t_s", log.t_s[i]}}.dump(), ""});
    }
  }
  store.end_run(run, {ExitStatus::success, "imported from " + log.source, ""});
  tx.commit();
  return run;
}

ForceLog export_forcelog(const Store& store, RunId run) {
  const std::string where = store.file().string() + ": run " + std::to_string(run);
  const auto start = store.run_start(run);
  const auto streams = store.streams(run);
  ForceLog log;
  log.source = where;
  log.rig = start.rig;
  log.material = start.material;
  log.moisture_pct = start.moisture_pct;

  const json meta = json::parse(start.metadata_json);
  if (meta.value("origin", "") == imported_marker) {
    for (const auto& pair : meta.at("metadata")) {
      log.metadata.emplace_back(pair.at(0).get<std::string>(), pair.at(1).get<std::string>());
    }
    log.speed_is_measured = meta.value("speed_is_measured", false);
    const auto* rate = log.find_metadata("sample_rate_hz");
    if (rate == nullptr ||
        forcelog::detail::parse_double(*rate, log.sample_rate_hz) != forcelog::detail::NumberStatus::ok) {
      throw StoreError(store.file().string(),
                       "run " + std::to_string(run) + ": imported metadata has no usable sample_rate_hz");
    }
  } else {
    // A run recorded by rheo itself: the metadata block is made from its start record.
    const auto t =
        std::find_if(streams.begin(), streams.end(), [](const Stream& s) { return s.descriptor.name == "t_s"; });
    log.sample_rate_hz = t != streams.end() ? t->descriptor.rate_hz : 0;
    log.metadata = {{"format", std::string(forcelog::format_id)},
                    {"rig", log.rig},
                    {"sample_rate_hz", forcelog::detail::shortest(log.sample_rate_hz)}};
    if (!log.material.empty()) {
      log.metadata.emplace_back("material", log.material);
    }
    if (log.moisture_pct) {
      log.metadata.emplace_back("moisture_pct", forcelog::detail::shortest(*log.moisture_pct));
    }
    if (!start.operator_name.empty()) {
      log.metadata.emplace_back("operator", start.operator_name);
    }
    log.metadata.emplace_back("started_at", start.started_at);
    log.metadata.emplace_back("run_id", std::to_string(run));
  }

  for (const auto& s : streams) {
    const auto& name = s.descriptor.name;
    log.columns.push_back(name);
    if (auto* numbers = numbers_of(log, name)) {
      *numbers = store.read_f64(s.id);
    } else if (name == "rep") {
      log.rep = store.read_i32(s.id);
    } else if (name == "phase") {
      const auto text = store.read_text(s.id);
      log.phase.reserve(text.size());
      for (std::size_t i = 0; i < text.size(); ++i) {
        const auto phase = forcelog::phase_from_string(text[i]);
        if (!phase) {
          throw StoreError(store.file().string(), where + ": stream 'phase' sample " + std::to_string(i) + " is '" +
                                                      text[i] + "', not work, tare or idle");
        }
        log.phase.push_back(*phase);
      }
    } else if (s.descriptor.type == SampleType::text) {
      log.extra.emplace_back(name, store.read_text(s.id));
    } else if (s.descriptor.type == SampleType::f64) {
      std::vector<std::string> text;
      for (double v : store.read_f64(s.id)) {
        text.push_back(forcelog::detail::shortest(v));
      }
      log.extra.emplace_back(name, std::move(text));
    } else {
      std::vector<std::string> text;
      for (std::int32_t v : store.read_i32(s.id)) {
        text.push_back(std::to_string(v));
      }
      log.extra.emplace_back(name, std::move(text));
    }
  }
  for (const auto& spec : forcelog::required_columns) {
    if (std::find(log.columns.begin(), log.columns.end(), spec.name) == log.columns.end()) {
      throw StoreError(store.file().string(), "run " + std::to_string(run) + " has no stream '" +
                                                  std::string(spec.name) + "': it cannot be exported as " +
                                                  std::string(forcelog::format_id));
    }
  }
  return log;
}

}  // namespace rheo::store
