#include "daq/spider8/amplifier.hpp"

namespace rheo::daq::spider8 {
namespace {

AmplifierIncident::Kind incident_kind(DriverEvent::Kind kind) {
  using In = AmplifierIncident::Kind;
  switch (kind) {
    case DriverEvent::Kind::warning:
      return In::warning;
    case DriverEvent::Kind::resync:
      return In::resync;
    case DriverEvent::Kind::reread:
      return In::reread;
    case DriverEvent::Kind::link_lost:
      return In::link_lost;
    case DriverEvent::Kind::link_restored:
      return In::link_restored;
    case DriverEvent::Kind::gap:
      return In::gap;
    case DriverEvent::Kind::overrun:
      return In::overrun;
  }
  return In::warning;
}

}  // namespace

Spider8Amplifier::Spider8Amplifier(Transport& link, DriverConfig config)
    : driver_(link, with_hook(std::move(config)), [this](const DriverEvent& e) {
        pending_.push_back({incident_kind(e.kind), e.message, e.at_sample, e.lost_samples});
      }) {}

DriverConfig Spider8Amplifier::with_hook(DriverConfig config) {
  config.while_waiting = [this] {
    if (hook_) hook_();
  };
  return config;
}

AmplifierBlock Spider8Amplifier::read() {
  const SampleBlock block = driver_.read();
  AmplifierBlock out;
  out.first_sample = block.first_sample;
  out.rate_hz = block.rate_hz;
  out.channels = block.channels;
  out.rows = block.rows;
  out.raw.assign(block.raw.begin(), block.raw.end());
  out.physical = block.physical;
  out.incidents.swap(pending_);
  out.backlog_rows = block.rows_waiting;
  out.counted_at = block.counted_at;
  return out;
}

}  // namespace rheo::daq::spider8
