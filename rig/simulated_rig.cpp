#include "rig/simulated_rig.hpp"

#include <algorithm>

#include "daq/lenze/device_server.hpp"
#include "daq/transport/device_endpoint.hpp"

namespace rheo::rig {

// The plant between the two simulators: the SPIDER8 thread asks it for transducer signals at
// each sample, the drive thread for the load torque. The drive's speed is read before the plant
// is locked and the torque is handed over through an atomic, so that the two simulators' locks
// are never held together (the drive calls cell_torque_Nm with its own lock held).
struct SimulatedRig::Coupling final : daq::spider8::SignalSource, daq::lenze::LoadTorque {
  Coupling(const profile::RigProfile& rig, const SimulatedRigOptions& o)
      : profile(rig), plant(rig, o.powder, o.seal, o.noise, o.seed, o.settle_time_constant_s, o.fill, o.effects) {}

  double mV_per_V(int channel, std::uint64_t sample_index, double rate_hz) override {
    const double speed = drive ? drive->state().cell_rpm : 0.0;
    std::lock_guard lock(mutex);
    if (sample_index != last_index) {
      plant.advance(static_cast<double>(sample_index) / rate_hz, speed);
      readings = plant.read(sample_index);
      last_index = sample_index;
      torque_Nm = plant.cell_torque_Nm();
    }
    // The inverse of the profile's linear calibration (profile::Channel).
    const auto to_mV_per_V = [](const profile::Channel& c, double value) {
      return c.zero_mV_per_V + value * c.sensitivity_mV_per_V / c.nominal_value;
    };
    if (channel == profile.normal_force.amplifier_channel) return to_mV_per_V(profile.normal_force, readings.Fn_N);
    if (channel == profile.tangential_force.amplifier_channel)
      return to_mV_per_V(profile.tangential_force, readings.Ft_N);
    if (channel == profile.bed_height.amplifier_channel) return to_mV_per_V(profile.bed_height, readings.delta_mm);
    return 0.0;
  }

  double cell_torque_Nm(double cell_speed_rpm) const override { return cell_speed_rpm > 0 ? torque_Nm.load() : 0.0; }

  profile::RigProfile profile;
  mutable std::mutex mutex;
  plant::RigPlant plant;
  plant::PlantReadings readings;
  std::vector<plant::BedFill> fills;
  std::uint64_t last_index = ~0ULL;
  std::atomic<double> torque_Nm{0.0};
  const daq::lenze::SimulatedDrive* drive = nullptr;
};

// The largest monitoring time the drive's code holds: a VD value of 4 decimals in 32 bits, in ms.
constexpr double max_watchdog_ms = 214748.0;

SimulatedRig::SimulatedRig(const profile::RigProfile& rig, SimulatedRigOptions options)
    : profile_(rig), options_(options), coupling_(std::make_shared<Coupling>(rig, options)) {
  daq::spider8::SimulatorOptions amp;
  amp.time_scale = options.time_scale;
  amp.seed = options.seed;
  amplifier_ = std::make_unique<daq::spider8::DeviceServer>(amp, coupling_, /*pace_to_baud=*/false);

  auto drive_options = daq::lenze::SimulatorOptions::from_profile(rig.drive);
  // The watchdog time in simulated seconds (the same wall-clock silence trips it), held to what the
  // monitoring-time code can carry (a VD value, at most 214748.3647 ms): at --speedup 300 a 1 s
  // watchdog would be 300000 ms, and the drive would refuse it; capped, 0.72 s of wall-clock silence trips it.
  const double watchdog_sim_s = std::min(rig.drive.watchdog_s * options.time_scale, max_watchdog_ms / 1000.0);
  drive_options.watchdog_ms = watchdog_sim_s * 1000.0;
  // A concealed motor_slip: the rotor slips more than the nameplate the drive compensates by.
  drive_options.motor.slip_factor *= coupling_->plant.motor_slip_factor();
  drive_ = std::make_unique<daq::lenze::SimulatedDrive>(drive_options, daq::lenze::CodeTable{});
  drive_->set_load(std::shared_ptr<const daq::lenze::LoadTorque>(coupling_, coupling_.get()));
  coupling_->drive = drive_.get();

  amplifier_endpoint_ = daq::open_device_endpoint("pty");
  drive_endpoint_ = daq::open_device_endpoint("pty");
  profile_.amplifier.link.port = amplifier_endpoint_->address();
  profile_.drive.link.port = drive_endpoint_->address();
  // The drive keeps the profile's 7E1: the serial transport accepts any format on a pty
  // (daq/transport/serial_transport.hpp).
  // Watchdog time as the host sets it, in simulated seconds, as the drive holds it (above).
  profile_.drive.watchdog_s = watchdog_sim_s;

  amplifier_thread_ = std::thread([this] { amplifier_->run(*amplifier_endpoint_, stop_); });
  drive_thread_ = std::thread([this] {
    daq::lenze::ServerOptions serve;
    serve.time_scale = options_.time_scale;
    daq::lenze::DeviceServer(*drive_, serve).run(*drive_endpoint_, stop_);
  });
}

SimulatedRig::~SimulatedRig() {
  stop_ = true;
  if (amplifier_thread_.joinable()) amplifier_thread_.join();
  if (drive_thread_.joinable()) drive_thread_.join();
}

plant::BedFill SimulatedRig::fill_cell() {
  std::lock_guard lock(coupling_->mutex);
  coupling_->fills.push_back(coupling_->plant.new_fill());
  return coupling_->fills.back();
}
std::vector<plant::BedFill> SimulatedRig::fills() const {
  std::lock_guard lock(coupling_->mutex);
  return coupling_->fills;
}
void SimulatedRig::lift_plate() {
  std::lock_guard lock(coupling_->mutex);
  coupling_->plant.lift_plate();
}
void SimulatedRig::lower_plate() {
  std::lock_guard lock(coupling_->mutex);
  coupling_->plant.lower_plate();
}
bool SimulatedRig::plate_lifted() const {
  std::lock_guard lock(coupling_->mutex);
  return coupling_->plant.plate_lifted();
}
plant::PlantReadings SimulatedRig::plant_state() const {
  std::lock_guard lock(coupling_->mutex);
  return coupling_->plant.state();
}

}  // namespace rheo::rig
