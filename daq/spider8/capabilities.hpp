#pragma once
// What a SPIDER8 can be asked to do, as data (spider8-protocol.md §4, §6), and the one check that turns a
// request it cannot honour into one clear error listing every problem. The driver checks before
// it sends anything; the simulator refuses the same combinations the device refuses.
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "daq/spider8/protocol.hpp"
#include "daq/transport/transport.hpp"

namespace rheo::daq::spider8 {

// Transducer mode/range pairs a module type accepts on a channel (§6 "Allowed ASA combinations").
struct ModuleCapability {
  int type = 0;
  std::vector<std::pair<int, int>> mode_ranges;  // (ASA mode, range code)
};
// nullopt for a type with no analog ASA modes (empty slot, digital I/O, auxiliary, unknown).
std::optional<ModuleCapability> module_capability(int module_type);
bool asa_allowed(int module_type, int mode, int range);

struct ChannelRequest {
  int channel = 0;
  std::string bridge = "full";  // "full", "half", "quarter"
  double range_mV_per_V = 3;
};

struct AcquisitionRequest {
  std::vector<ChannelRequest> channels;
  double sample_rate_hz = 50;
  std::string filter = "bessel";  // "mean", "butterworth", "bessel"
  double cutoff_hz = 5;           // 0 = no filter (mean filter, fc 1199)
};

// Refusals gathered by check(); what() lists them all, one per line.
class CapabilityError : public std::invalid_argument {
 public:
  explicit CapabilityError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

std::optional<Filter> filter_from_name(std::string_view name);

// Values per second a link can carry in measurement blocks: 2 bytes per value at the link's
// characters per second (§5 "RS-232 throughput"), before polling overhead.
double link_values_per_second(const SerialSettings& link);
// The highest ICR rate whose `channels` values per second fit within `fill` of the link (0.95 leaves
// room for the MSV?/OMB? exchange and the block framing).
std::optional<double> highest_sustainable_rate_hz(const SerialSettings& link, std::size_t channels, double fill = 0.95);

// The central check. `modules` are AID? pairs (channel, type); empty = do not check modules.
// `link` (the operating format) is checked for throughput when given. Throws CapabilityError.
void check_request(const AcquisitionRequest& request, const std::vector<std::pair<int, int>>& modules,
                   const std::optional<SerialSettings>& link = std::nullopt, bool spider8_30 = false);

}  // namespace rheo::daq::spider8
