#pragma once
// The SPIDER8 driver behind the engine's daq::Amplifier: blocks converted to the device-neutral
// form, the driver's events handed over with the next block.
#include <functional>
#include <vector>

#include "daq/amplifier.hpp"
#include "daq/spider8/driver.hpp"

namespace rheo::daq::spider8 {

class Spider8Amplifier final : public Amplifier {
 public:
  // `config.while_waiting` is replaced by the hook given to while_waiting().
  Spider8Amplifier(Transport& link, DriverConfig config);

  std::string start_session() override { return driver_.start_session().text; }
  void configure() override { driver_.configure(); }
  void start() override { driver_.start(); }
  AmplifierBlock read() override;
  void stop() override { driver_.stop(); }
  void while_waiting(std::function<void()> hook) override { hook_ = std::move(hook); }

  Driver& driver() { return driver_; }

 private:
  DriverConfig with_hook(DriverConfig config);

  std::function<void()> hook_;
  std::vector<AmplifierIncident> pending_;
  Driver driver_;
};

}  // namespace rheo::daq::spider8
