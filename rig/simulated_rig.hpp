#pragma once
// The whole rig simulated: a SPIDER8 simulator and a Lenze drive simulator, each on its own pty
// speaking the real protocol, coupled through the plant model so that the forces follow the
// drive's actual (ramping, slipping) speed and the bed's torque loads the motor. One object
// builds it; the real drivers and the real run engine talk to it as to the hardware.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "daq/lenze/simulated_device.hpp"
#include "daq/spider8/device_server.hpp"
#include "plant/rig_plant.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::rig {

struct SimulatedRigOptions {
  double time_scale = 50;  // simulated seconds per wall-clock second
  std::uint64_t seed = 1;
  plant::PowderModel powder;
  plant::SealFriction seal;
  plant::TransducerNoise noise;
  plant::FillScatter fill;  // the bed's scatter from fill to fill, seeded by `seed`
  double settle_time_constant_s = 4;
  // Concealed effects (plant/effect_registry.hpp), in the plant and, for motor_slip, in the drive's
  // motor: `rheo dryrun --effect`.
  std::vector<plant::EffectSpec> effects;
};

class SimulatedRig {
 public:
  SimulatedRig(const profile::RigProfile& rig, SimulatedRigOptions options);
  ~SimulatedRig();
  SimulatedRig(const SimulatedRig&) = delete;
  SimulatedRig& operator=(const SimulatedRig&) = delete;

  // The profile to run against: the rig's, with the amplifier and drive ports on the simulators'
  // ptys and the drive's watchdog scaled with the time scale (so that it trips after the same
  // wall-clock silence as on the real rig).
  const profile::RigProfile& profile() const { return profile_; }
  const SimulatedRigOptions& options() const { return options_; }

  // What the (simulated) operator does at a prompt. fill_cell() is the plan's "fill the cell"
  // prompt: the plant draws the next fill's bed (plant::draw_fill); call it once per fill.
  plant::BedFill fill_cell();
  // Every fill so far, in order (empty before the first: the nominal bed).
  std::vector<plant::BedFill> fills() const;
  void lift_plate();
  void lower_plate();
  bool plate_lifted() const;
  plant::PlantReadings plant_state() const;

  daq::spider8::DeviceServer& amplifier() { return *amplifier_; }
  daq::lenze::SimulatedDrive& drive() { return *drive_; }

  struct Coupling;  // the plant shared by both simulators

 private:
  profile::RigProfile profile_;
  SimulatedRigOptions options_;
  std::shared_ptr<Coupling> coupling_;
  std::unique_ptr<daq::spider8::DeviceServer> amplifier_;
  std::unique_ptr<daq::lenze::SimulatedDrive> drive_;
  std::unique_ptr<daq::DeviceEndpoint> amplifier_endpoint_, drive_endpoint_;
  std::atomic<bool> stop_{false};
  std::thread amplifier_thread_, drive_thread_;
};

}  // namespace rheo::rig
