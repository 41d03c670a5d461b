#include "daq/transport/loopback.hpp"

#include <algorithm>
#include <array>
#include <thread>

namespace rheo::daq {

using Clock = std::chrono::steady_clock;

struct LoopbackLink::State {
  struct Pending {
    std::uint8_t byte;
    Clock::time_point readable_at;
    bool corrupted = false;
  };
  struct Lane {
    std::deque<Pending> queue;
    LinkFaults faults;
    LinkCounters counters;
    std::deque<std::uint64_t> corrupt_at;  // absolute byte numbers (counters.written)
  };

  mutable std::mutex mutex;
  std::condition_variable arrived;
  std::mt19937_64 random;
  std::array<Lane, 2> lanes;                       // indexed by Direction
  std::array<unsigned, 2> forced_timeouts{0, 0};   // indexed by End
  std::array<SerialSettings, 2> settings;          // indexed by End
  std::array<std::uint64_t, 2> line_errors{0, 0};  // indexed by End
  bool cut = false;
  Clock::time_point restorable_at{};
  std::uint64_t generation = 0;  // disconnects so far; device_endpoint() hands out once per value
  std::uint64_t handed_out = ~std::uint64_t{0};

  Lane& lane(Direction d) { return lanes[static_cast<std::size_t>(d)]; }
  bool chance(double p) { return p > 0 && std::uniform_real_distribution<double>{0, 1}(random) < p; }

  void push(Direction d, std::span<const std::uint8_t> bytes) {
    auto& l = lane(d);
    const auto when = Clock::now() + l.faults.delay;
    for (std::uint8_t b : bytes) {
      const auto number = l.counters.written++;
      bool corrupted = false;
      if (!l.corrupt_at.empty() && l.corrupt_at.front() == number) {
        l.corrupt_at.pop_front();
        b ^= 0x01;
        ++l.counters.corrupted;
        corrupted = true;
      }
      if (chance(l.faults.drop_probability)) {
        // A byte lost on a serial line is a receiver overrun or a framing error: the UART counts it.
        ++l.counters.dropped;
        ++line_errors[d == Direction::host_to_device ? 1 : 0];
        continue;
      }
      if (chance(l.faults.corrupt_probability)) {
        b ^= static_cast<std::uint8_t>(1u << std::uniform_int_distribution<unsigned>{0, 7}(random));
        ++l.counters.corrupted;
        corrupted = true;
      }
      l.queue.push_back({b, when, corrupted});
      if (chance(l.faults.duplicate_probability)) {
        l.queue.push_back({b, when, corrupted});
        ++l.counters.duplicated;
      }
    }
  }
};

namespace {

class LoopbackEnd final : public Transport {
 public:
  LoopbackEnd(std::shared_ptr<LoopbackLink::State> state, End end) : state_(std::move(state)), end_(end) {}

  void write(std::span<const std::uint8_t> bytes) override {
    std::lock_guard lock(state_->mutex);
    if (state_->cut || closed_) throw LinkError(describe() + ": link is down");
    state_->push(outgoing(), bytes);
    state_->arrived.notify_all();
  }
  using Transport::write;

  std::size_t read_some(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override {
    const auto deadline = Clock::now() + timeout;
    std::unique_lock lock(state_->mutex);
    auto& forced = state_->forced_timeouts[index()];
    if (forced > 0) {
      --forced;
      lock.unlock();
      std::this_thread::sleep_until(deadline);
      return 0;
    }
    auto& lane = state_->lane(incoming());
    for (;;) {
      if (state_->cut || closed_) throw LinkError(describe() + ": link is down");
      const auto now = Clock::now();
      if (!lane.queue.empty() && lane.queue.front().readable_at <= now) {
        std::size_t n = 0;
        // A single flipped bit is a parity error for a receiver that checks parity.
        const bool checks_parity = state_->settings[index()].parity != Parity::none;
        while (n < buffer.size() && !lane.queue.empty() && lane.queue.front().readable_at <= now) {
          if (lane.queue.front().corrupted && checks_parity) ++state_->line_errors[index()];
          buffer[n++] = lane.queue.front().byte;
          lane.queue.pop_front();
        }
        return n;
      }
      if (now >= deadline) return 0;
      auto wake = deadline;
      if (!lane.queue.empty()) wake = std::min(wake, lane.queue.front().readable_at);
      state_->arrived.wait_until(lock, wake);
    }
  }

  void configure(const SerialSettings& settings) override {
    std::lock_guard lock(state_->mutex);
    state_->settings[index()] = settings;
  }
  SerialSettings settings() const override {
    std::lock_guard lock(state_->mutex);
    return state_->settings[index()];
  }
  std::optional<SerialSettings> peer_settings() const override {
    std::lock_guard lock(state_->mutex);
    return state_->settings[1 - index()];
  }
  void discard_input() override {
    std::lock_guard lock(state_->mutex);
    state_->lane(incoming()).queue.clear();
  }
  void reopen() override {
    std::lock_guard lock(state_->mutex);
    if (state_->cut) {
      if (Clock::now() < state_->restorable_at) throw LinkError(describe() + ": cannot reopen, link is down");
      state_->cut = false;
      state_->arrived.notify_all();
    }
    closed_ = false;
    state_->lane(incoming()).queue.clear();
  }
  void close() override {
    std::lock_guard lock(state_->mutex);
    closed_ = true;
  }
  std::uint64_t line_errors() const override {
    std::lock_guard lock(state_->mutex);
    return state_->line_errors[index()];
  }
  std::string describe() const override { return end_ == End::host ? "loopback:host" : "loopback:device"; }

 private:
  std::size_t index() const { return static_cast<std::size_t>(end_); }
  Direction outgoing() const { return end_ == End::host ? Direction::host_to_device : Direction::device_to_host; }
  Direction incoming() const { return end_ == End::host ? Direction::device_to_host : Direction::host_to_device; }

  std::shared_ptr<LoopbackLink::State> state_;
  End end_;
  bool closed_ = false;
};

class LoopbackEndpoint final : public DeviceEndpoint {
 public:
  LoopbackEndpoint(std::shared_ptr<LoopbackLink::State> state, Transport& device)
      : state_(std::move(state)), device_(device) {}
  std::string address() const override { return "loopback"; }
  std::unique_ptr<Transport> accept(std::chrono::milliseconds timeout) override {
    std::unique_lock lock(state_->mutex);
    const auto deadline = Clock::now() + timeout;
    // The device side comes back when the host has reopened after a cut, or when the outage ends.
    while (state_->cut || state_->handed_out == state_->generation) {
      if (state_->cut && Clock::now() >= state_->restorable_at) {
        state_->cut = false;
        state_->arrived.notify_all();
        continue;
      }
      if (state_->arrived.wait_until(lock, deadline) == std::cv_status::timeout) return nullptr;
    }
    state_->handed_out = state_->generation;
    return std::make_unique<detail::TransportRef>(device_);
  }

 private:
  std::shared_ptr<LoopbackLink::State> state_;
  Transport& device_;
};

}  // namespace

LoopbackLink::LoopbackLink(std::uint64_t seed, const SerialSettings& settings) : state_(std::make_shared<State>()) {
  state_->random.seed(seed);
  state_->settings = {settings, settings};
  host_ = std::make_unique<LoopbackEnd>(state_, End::host);
  device_ = std::make_unique<LoopbackEnd>(state_, End::device);
  endpoint_ = std::make_unique<LoopbackEndpoint>(state_, *device_);
}

LoopbackLink::~LoopbackLink() = default;

Transport& LoopbackLink::host() { return *host_; }
Transport& LoopbackLink::device() { return *device_; }
DeviceEndpoint& LoopbackLink::device_endpoint() { return *endpoint_; }

void LoopbackLink::set_faults(Direction direction, const LinkFaults& faults) {
  std::lock_guard lock(state_->mutex);
  state_->lane(direction).faults = faults;
}

void LoopbackLink::force_timeouts(End end, unsigned reads) {
  std::lock_guard lock(state_->mutex);
  state_->forced_timeouts[static_cast<std::size_t>(end)] = reads;
}

void LoopbackLink::corrupt_byte(Direction direction, std::uint64_t n) {
  std::lock_guard lock(state_->mutex);
  auto& lane = state_->lane(direction);
  lane.corrupt_at.push_back(lane.counters.written + n);
  std::sort(lane.corrupt_at.begin(), lane.corrupt_at.end());
}

void LoopbackLink::disconnect(std::chrono::milliseconds outage) {
  std::lock_guard lock(state_->mutex);
  state_->cut = true;
  ++state_->generation;
  state_->restorable_at = Clock::now() + outage;
  for (auto& lane : state_->lanes) lane.queue.clear();
  state_->arrived.notify_all();
}

void LoopbackLink::restore() {
  std::lock_guard lock(state_->mutex);
  state_->restorable_at = Clock::now();
  state_->arrived.notify_all();
}

bool LoopbackLink::connected() const {
  std::lock_guard lock(state_->mutex);
  return !state_->cut;
}

LinkCounters LoopbackLink::counters(Direction direction) const {
  std::lock_guard lock(state_->mutex);
  return state_->lane(direction).counters;
}

}  // namespace rheo::daq
