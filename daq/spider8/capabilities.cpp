#include "daq/spider8/capabilities.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace rheo::daq::spider8 {

namespace {

std::vector<std::pair<int, int>> bridges(std::initializer_list<int> modes) {
  std::vector<std::pair<int, int>> out;
  for (int m : modes)
    for (int r = 700; r <= 703; ++r) out.emplace_back(m, r);
  return out;
}

std::string join(const std::vector<std::string>& lines) {
  std::string out = "the SPIDER8 cannot do what was asked:";
  for (const auto& l : lines) out += "\n  - " + l;
  return out;
}

}  // namespace

CapabilityError::CapabilityError(std::vector<std::string> problems)
    : std::invalid_argument(join(problems)), problems_(std::move(problems)) {}

std::optional<ModuleCapability> module_capability(int type) {
  ModuleCapability cap{type, {}};
  switch (type) {
    case 5051:  // CF channels 0/1: bridges, voltage 420/712, counters
      cap.mode_ranges = bridges({350, 351});
      cap.mode_ranges.emplace_back(420, 712);
      for (int m = 520; m <= 523; ++m) {
        for (int r = 740; r <= 744; ++r) cap.mode_ranges.emplace_back(m, r);
        for (int r = 750; r <= 754; ++r) cap.mode_ranges.emplace_back(m, r);
        cap.mode_ranges.emplace_back(m, 760);
        cap.mode_ranges.emplace_back(m, 761);
      }
      return cap;
    case 5052:  // CF channels 2/3: no quarter bridge
    case 5053:  // SR55
      cap.mode_ranges = bridges({350, 351});
      cap.mode_ranges.emplace_back(420, 712);
      return cap;
    case 5057:  // Spider8-30 motherboard
    case 5058:  // SR30
      cap.mode_ranges = bridges({350, 351, 352});
      cap.mode_ranges.emplace_back(420, 712);
      return cap;
    case 5054:  // SR01 DC module
      for (int r = 710; r <= 712; ++r) cap.mode_ranges.emplace_back(420, r);
      cap.mode_ranges.emplace_back(421, 720);
      cap.mode_ranges.emplace_back(421, 721);
      for (int m = 450; m <= 456; ++m) cap.mode_ranges.emplace_back(m, 710);
      cap.mode_ranges.emplace_back(475, 730);
      cap.mode_ranges.emplace_back(475, 731);
      for (int m = 501; m <= 503; ++m) cap.mode_ranges.emplace_back(m, 731);
      return cap;
    default:
      return std::nullopt;
  }
}

bool asa_allowed(int module_type, int mode, int range) {
  const auto cap = module_capability(module_type);
  return cap &&
         std::find(cap->mode_ranges.begin(), cap->mode_ranges.end(), std::pair{mode, range}) != cap->mode_ranges.end();
}

std::optional<Filter> filter_from_name(std::string_view name) {
  if (name == "mean") return Filter::mean;
  if (name == "butterworth") return Filter::butterworth;
  if (name == "bessel") return Filter::bessel;
  return std::nullopt;
}

double link_values_per_second(const SerialSettings& link) { return characters_per_second(link) / 2.0; }

std::optional<double> highest_sustainable_rate_hz(const SerialSettings& link, std::size_t channels, double fill) {
  if (channels == 0) return std::nullopt;
  std::optional<double> best;
  const double capacity = fill * link_values_per_second(link);
  for (const auto& [code, rate] : icr_table())
    if (rate * static_cast<double>(channels) <= capacity) best = rate;
  return best;
}

void check_request(const AcquisitionRequest& request, const std::vector<std::pair<int, int>>& modules,
                   const std::optional<SerialSettings>& link, bool spider8_30) {
  std::vector<std::string> problems;
  if (request.channels.empty()) problems.push_back("no channel selected");
  std::set<int> seen;
  for (const auto& ch : request.channels) {
    const std::string where = fmt::format("channel {}", ch.channel);
    if (ch.channel < 0 || ch.channel > 79 || ch.channel % channels_per_device > 7) {
      problems.push_back(fmt::format("{}: not an analog channel (0-7, +10 per chained device)", where));
      continue;
    }
    if (!seen.insert(ch.channel).second) problems.push_back(fmt::format("{}: selected twice", where));
    const auto mode = bridge_mode(ch.bridge);
    const auto range = bridge_range_code(ch.range_mV_per_V);
    if (!mode) problems.push_back(fmt::format("{}: bridge '{}' is not one of full, half, quarter", where, ch.bridge));
    if (!range)
      problems.push_back(fmt::format("{}: range {} mV/V is not one of 3, 12, 125, 500 mV/V", where, ch.range_mV_per_V));
    if (!mode || !range || modules.empty()) continue;
    const auto module =
        std::find_if(modules.begin(), modules.end(), [&](const auto& m) { return m.first == ch.channel; });
    if (module == modules.end()) {
      problems.push_back(fmt::format("{}: the device reports no such channel (AID?)", where));
    } else if (!asa_allowed(module->second, *mode, *range)) {
      problems.push_back(fmt::format("{}: a {} does not take a {} bridge at {} mV/V", where,
                                     describe_module(module->second), ch.bridge, ch.range_mV_per_V));
    }
  }
  if (!icr_code(request.sample_rate_hz)) {
    std::vector<double> rates;
    for (const auto& [code, rate] : icr_table()) rates.push_back(rate);
    problems.push_back(
        fmt::format("sample rate {} /s is not one of {}", request.sample_rate_hz, fmt::join(rates, ", ")));
  }
  const auto filter = filter_from_name(request.filter);
  if (!filter) problems.push_back(fmt::format("filter '{}' is not one of mean, butterworth, bessel", request.filter));
  if (request.cutoff_hz != 0 && icr_code(request.sample_rate_hz)) {
    const auto allowed = allowed_cutoffs_hz(request.sample_rate_hz, spider8_30);
    if (std::find(allowed.begin(), allowed.end(), request.cutoff_hz) == allowed.end())
      problems.push_back(fmt::format("filter cut-off {} Hz is not allowed at {} /s (allowed: {} Hz)", request.cutoff_hz,
                                     request.sample_rate_hz, fmt::join(allowed, ", ")));
  } else if (request.cutoff_hz == 0 && filter && *filter != Filter::mean && icr_code(request.sample_rate_hz)) {
    problems.push_back("no cut-off (0 Hz) is possible only with the mean filter");
  }
  if (link && icr_code(request.sample_rate_hz) && !request.channels.empty()) {
    const double wanted = request.sample_rate_hz * static_cast<double>(request.channels.size());
    const double capacity = link_values_per_second(*link);
    if (wanted > capacity)
      problems.push_back(
          fmt::format("{} channels at {} /s = {} values/s, but {} carries at most {:.0f} values/s: the "
                      "device buffer would overrun",
                      request.channels.size(), request.sample_rate_hz, wanted, to_string(*link), capacity));
  }
  if (!problems.empty()) throw CapabilityError(std::move(problems));
}

}  // namespace rheo::daq::spider8
