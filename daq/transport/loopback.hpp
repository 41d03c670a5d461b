#pragma once
// An in-process link with two ends, for tests: the driver gets host(), the simulator serves
// device() (or device_endpoint()). Each direction can drop, duplicate, corrupt and delay bytes;
// either end can be made to time out; the whole link can be cut and restored. All randomness
// comes from one seed, so a failing test replays exactly.
//
//   LoopbackLink link{42};
//   link.set_faults(Direction::device_to_host, {.corrupt_probability = 0.001});
//   link.force_timeouts(End::host, 2);          // the next two host reads see silence
//   link.disconnect(std::chrono::milliseconds{200});  // both ends throw LinkError; host reopen()
//                                                     // fails until 200 ms have passed
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <random>

#include "daq/transport/device_endpoint.hpp"
#include "daq/transport/transport.hpp"

namespace rheo::daq {

enum class Direction { host_to_device, device_to_host };
enum class End { host, device };

// A dropped byte, and a corrupted one on a link with parity, raise the receiving end's
// line_errors() as a UART's error counters would; a duplicated byte does not (no UART makes one).
struct LinkFaults {
  double drop_probability = 0;         // per byte
  double duplicate_probability = 0;    // per byte: delivered twice
  double corrupt_probability = 0;      // per byte: one random bit flipped
  std::chrono::milliseconds delay{0};  // every byte becomes readable this long after its write
};

struct LinkCounters {
  std::uint64_t written = 0;
  std::uint64_t dropped = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t corrupted = 0;
};

class LoopbackLink {
 public:
  explicit LoopbackLink(std::uint64_t seed = 1, const SerialSettings& settings = {});
  ~LoopbackLink();
  LoopbackLink(const LoopbackLink&) = delete;
  LoopbackLink& operator=(const LoopbackLink&) = delete;

  Transport& host();
  Transport& device();
  // Hands out device() once per connection: again after each disconnect has been restored.
  DeviceEndpoint& device_endpoint();

  void set_faults(Direction direction, const LinkFaults& faults);
  // The next `reads` read_some calls on `end` wait their full timeout and return nothing, even if
  // bytes are waiting (they stay queued).
  void force_timeouts(End end, unsigned reads);
  // Flips bit 0 of the n-th byte (0 = the next one) written in `direction` from now on.
  void corrupt_byte(Direction direction, std::uint64_t n);
  // Cuts the link: queued bytes are lost, reads and writes on both ends throw LinkError. The host
  // end's reopen() succeeds again after `outage` (restore() ends it at once).
  void disconnect(std::chrono::milliseconds outage = std::chrono::hours{24 * 365});
  void restore();
  bool connected() const;
  LinkCounters counters(Direction direction) const;

  struct State;

 private:
  std::shared_ptr<State> state_;
  std::unique_ptr<Transport> host_;
  std::unique_ptr<Transport> device_;
  std::unique_ptr<DeviceEndpoint> endpoint_;
};

}  // namespace rheo::daq
