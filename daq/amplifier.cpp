#include "daq/amplifier.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace rheo::daq {

std::string_view to_string(AmplifierIncident::Kind kind) {
  using Kind = AmplifierIncident::Kind;
  switch (kind) {
    case Kind::warning:
      return "warning";
    case Kind::resync:
      return "resync";
    case Kind::reread:
      return "reread";
    case Kind::link_lost:
      return "link_lost";
    case Kind::link_restored:
      return "link_restored";
    case Kind::gap:
      return "gap";
    case Kind::overrun:
      return "overrun";
  }
  return "?";
}

std::size_t AmplifierBlock::position_of(int channel) const {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i] == channel) return i;
  throw std::runtime_error(fmt::format("amplifier block has no channel {}", channel));
}

}  // namespace rheo::daq
