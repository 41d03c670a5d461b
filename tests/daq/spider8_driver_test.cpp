// One driver suite, run against the simulated SPIDER8 over a pty and through the fault-injecting
// loopback (GENERATE picks the link).
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <map>
#include <thread>

#include "daq/spider8/capabilities.hpp"
#include "spider8_rig.hpp"

using namespace rheo::daq;
using namespace rheo::daq::spider8;
using namespace rheo::daq::spider8::testing;
using namespace std::chrono_literals;

namespace {

DriverConfig rig_config(double rate_hz = 50, double cutoff_hz = 5) {
  DriverConfig c;
  c.channels = {
      {0, "full", 3, Calibration{"normal_force", "N", 200, 1.0, 0.0}},
      {1, "full", 3, Calibration{"tangential_force", "N", 200, 1.0, 0.0}},
      {2, "full", 125, Calibration{"bed_height", "mm", 10, 80.0, 0.0}},
  };
  c.sample_rate_hz = rate_hz;
  c.filter = "bessel";
  c.cutoff_hz = cutoff_hz;
  c.power_on = {9600, 8, Parity::even, 1};
  c.operating_baud = 76800;
  c.reply_timeout = 300ms;
  c.reconnect_wait = 100ms;
  c.poll_period_s = 0.05;
  return c;
}

// Every delivered value must be the sequence pattern at its device sample index; gaps and
// overruns say where the device restarted counting.
struct SequenceCheck {
  std::uint64_t rows = 0;
  std::uint64_t wrong = 0;
  std::uint64_t expected_next = 0;
  std::uint64_t out_of_order = 0;

  void check(const SampleBlock& b, const std::vector<DriverEvent>& events) {
    std::uint64_t origin = 0;
    for (const auto& e : events)
      if ((e.kind == DriverEvent::Kind::gap || e.kind == DriverEvent::Kind::overrun) && e.resumed_at <= b.first_sample)
        origin = e.resumed_at;
    if (b.first_sample < expected_next) ++out_of_order;
    for (std::size_t r = 0; r < b.rows; ++r)
      for (std::size_t c = 0; c < b.channels.size(); ++c)
        if (b.raw[b.at(r, c)] != SequenceSignal::expected_digits(b.channels[c], b.first_sample + r - origin)) ++wrong;
    rows += b.rows;
    expected_next = b.first_sample + b.rows;
  }
};

std::shared_ptr<SequenceSignal> sequence_source() {
  return std::make_shared<SequenceSignal>(std::map<int, double>{{0, 3.0}, {1, 3.0}, {2, 125.0}});
}

std::size_t count(const std::vector<DriverEvent>& events, DriverEvent::Kind kind) {
  return static_cast<std::size_t>(
      std::count_if(events.begin(), events.end(), [&](const auto& e) { return e.kind == kind; }));
}

}  // namespace

TEST_CASE("session start, identity and modules") {
  const auto kind = GENERATE(LinkKind::pty, LinkKind::loopback);
  INFO("link: " << to_string(kind));
  SimulatedRig rig(kind, {}, std::make_shared<ConstantSignal>());
  Driver amp(rig.host(), rig_config());
  const auto id = amp.start_session();
  CHECK(id.maker == "HBM");
  CHECK(id.type == "Spider8-55/01");
  CHECK(id.serial == "F00197");
  CHECK(rig.host().settings().baud == 76800);  // switched with BDR1415
  const auto modules = amp.modules();
  REQUIRE(modules.size() == 10);
  CHECK(modules[2] == std::pair{2, 5052});
}

TEST_CASE("parity fallback: a device set to no parity is found and used") {
  const auto kind = GENERATE(LinkKind::pty, LinkKind::loopback);
  INFO("link: " << to_string(kind));
  SimulatorOptions options;
  options.stored_parity = Parity::none;
  SimulatedRig rig(kind, options, std::make_shared<ConstantSignal>());
  auto config = rig_config();
  config.operating_baud = 9600;
  Driver amp(rig.host(), config);
  amp.start_session();
  CHECK(rig.host().settings().parity == Parity::none);
  amp.configure();
}

TEST_CASE("configured channels stream in mV/V and, through the calibration, in N and mm") {
  const auto kind = GENERATE(LinkKind::pty, LinkKind::loopback);
  INFO("link: " << to_string(kind));
  // §8's values: 0.150 mV/V on 3 mV/V = 1250 digits; 40 mV/V on 125 mV/V = 8000 digits.
  auto signals = std::make_shared<ConstantSignal>(std::map<int, double>{{0, 0.150}, {1, -0.6}, {2, 40.0}});
  SimulatedRig rig(kind, {}, signals);
  Driver amp(rig.host(), rig_config());
  amp.start_session();
  amp.configure();
  amp.start();
  std::uint64_t rows = 0;
  while (rows < 20) {
    const auto b = amp.read();
    REQUIRE(b.channels == std::vector<int>{0, 1, 2});
    CHECK(b.first_sample == rows);
    for (std::size_t r = 0; r < b.rows; ++r) {
      CHECK(b.raw[b.at(r, 0)] == 1250);
      CHECK(b.raw[b.at(r, 1)] == -5000);
      CHECK(b.raw[b.at(r, 2)] == 8000);
      CHECK(b.mV_per_V[b.at(r, 0)] == Approx(0.150));
      CHECK(b.physical[b.at(r, 0)] == Approx(30.0));  // 200 N * 0.150 / 1.0
      CHECK(b.physical[b.at(r, 1)] == Approx(-120.0));
      CHECK(b.physical[b.at(r, 2)] == Approx(5.0));  // 10 mm * 40 / 80
    }
    CHECK(b.units == std::vector<std::string>{"N", "N", "mm"});
    CHECK(b.time_s(0) == Approx(static_cast<double>(rows) / 50.0));
    rows += b.rows;
  }
  amp.stop();
}

TEST_CASE("a reader that falls behind is told how many rows the device still holds, and since when") {
  auto signals = std::make_shared<ConstantSignal>(std::map<int, double>{{0, 0.150}, {1, -0.6}, {2, 40.0}});
  SimulatedRig rig(LinkKind::pty, {}, signals);
  auto config = rig_config();
  config.assumptions.max_values_per_omb = 30;  // 10 rows of 3 channels per block: a backlog stays
  Driver amp(rig.host(), config);
  amp.start_session();
  amp.configure();
  const auto started = std::chrono::steady_clock::now();
  amp.start();
  std::this_thread::sleep_for(1s);  // 50 rows at 50 Hz, read nothing
  const auto b = amp.read();
  const auto after = std::chrono::steady_clock::now();
  CHECK(b.rows == 10);
  CHECK(b.counted_at >= started);
  CHECK(b.counted_at <= after);
  // The device's count when asked: what it measured by then (give or take one row of timing).
  const double measured = std::chrono::duration<double>(b.counted_at - started).count() * 50.0;
  const double counted = static_cast<double>(b.first_sample + b.rows + b.rows_waiting);
  CHECK(counted >= 45);
  CHECK(counted <= measured + 2);
  // The backlog goes as the reader catches up (10 rows a read, the device adding 50 a second),
  // each block continuing the last.
  std::uint64_t expected_first = b.first_sample + b.rows, least_waiting = b.rows_waiting;
  for (int i = 0; i < 50 && least_waiting >= 10; ++i) {
    const auto next = amp.read();
    CHECK(next.first_sample == expected_first);
    expected_first += next.rows;
    least_waiting = std::min(least_waiting, next.rows_waiting);
  }
  CHECK(least_waiting < 10);
  amp.stop();
}

TEST_CASE("taring zeroes the tare-enabled channels") {
  const auto kind = GENERATE(LinkKind::pty, LinkKind::loopback);
  INFO("link: " << to_string(kind));
  auto signals = std::make_shared<ConstantSignal>(std::map<int, double>{{0, 0.3}, {1, 0.0}, {2, 10.0}});
  SimulatedRig rig(kind, {}, signals);
  Driver amp(rig.host(), rig_config());
  amp.start_session();
  amp.configure();
  amp.tare();
  amp.start();
  const auto b = amp.read();
  REQUIRE(b.rows > 0);
  CHECK(b.raw[b.at(0, 0)] == 0);
  CHECK(b.raw[b.at(0, 2)] == 0);
  amp.stop();
}

TEST_CASE("requests the device cannot honour are one clear error before anything is sent") {
  SimulatedRig rig(LinkKind::loopback, {}, std::make_shared<ConstantSignal>());
  auto config = rig_config(55, 7);
  config.channels[2].bridge = "quarter";  // channel 2 is a motherboard CF channel: no quarter bridge
  Driver amp(rig.host(), config);
  amp.start_session();
  try {
    amp.configure();
    FAIL("configure() accepted an impossible request");
  } catch (const CapabilityError& e) {
    CHECK(e.problems().size() == 2);
    CHECK_THAT(e.what(), Catch::Contains("channel 2") && Catch::Contains("quarter"));
    CHECK_THAT(e.what(), Catch::Contains("sample rate 55"));
  }
  SECTION("and a rate the link cannot carry is refused too") {
    auto fast = rig_config(2400, 300);
    fast.operating_baud = 9600;
    Driver amp2(rig.host(), fast);
    amp2.start_session();
    CHECK_THROWS_WITH(amp2.configure(), Catch::Contains("overrun"));
  }
}

TEST_CASE("short sequence-checked throughput at 76800 baud: no sample lost") {
  const auto kind = GENERATE(LinkKind::pty, LinkKind::loopback);
  INFO("link: " << to_string(kind));
  SimulatedRig rig(kind, {}, sequence_source());
  // 1 channel at 3200/s is the highest rate 76800 8E1 sustains (3491 values/s at most).
  auto config = rig_config(3200, 300);
  config.channels.resize(1);
  config.poll_period_s = 0.2;
  REQUIRE(highest_sustainable_rate_hz({76800, 8, Parity::even, 1}, 1) == 3200.0);
  Driver amp(rig.host(), config);
  amp.start_session();
  amp.configure();
  amp.start();
  SequenceCheck seq;
  while (seq.rows < 4800) seq.check(amp.read(), amp.events());
  amp.stop();
  CHECK(seq.wrong == 0);
  CHECK(seq.out_of_order == 0);
  CHECK(count(amp.events(), DriverEvent::Kind::gap) == 0);
  CHECK(count(amp.events(), DriverEvent::Kind::overrun) == 0);
}

TEST_CASE("injected device faults end in recovery, never in a wrong value") {
  const auto kind = GENERATE(LinkKind::pty, LinkKind::loopback);
  INFO("link: " << to_string(kind));
  SimulatedRig rig(kind, {}, sequence_source());
  Driver amp(rig.host(), rig_config(200, 20));
  amp.start_session();
  amp.configure();
  amp.start();
  SequenceCheck seq;
  auto read_rows = [&](std::uint64_t n) {
    const auto until = seq.rows + n;
    while (seq.rows < until) seq.check(amp.read(), amp.events());
  };
  read_rows(50);
  auto& faults = rig.simulator().faults();

  SECTION("parity errors and garbled commands are retried") {
    faults.parity_errors(3);
    read_rows(50);
    const auto after_parity = amp.stats().retries;
    CHECK(after_parity >= 1);
    faults.unknown_commands(2);
    read_rows(50);
    CHECK(amp.stats().retries > after_parity);
    CHECK(count(amp.events(), DriverEvent::Kind::gap) == 0);
  }
  SECTION("line noise before a reply is dropped") {
    for (int i = 0; i < 4; ++i) {
      faults.garbage_before_next_reply(7);
      read_rows(20);
    }
    CHECK(amp.stats().resyncs >= 1);
    CHECK(count(amp.events(), DriverEvent::Kind::gap) == 0);
  }
  SECTION("slow replies within the timeout cost nothing") {
    faults.slow_replies(100ms);
    read_rows(60);
    faults.slow_replies(0ms);
    CHECK(count(amp.events(), DriverEvent::Kind::gap) == 0);
  }
  SECTION("an overrun is reported with the samples it cost, and streaming goes on") {
    faults.overrun();
    read_rows(100);
    REQUIRE(count(amp.events(), DriverEvent::Kind::overrun) == 1);
  }
  SECTION("a device that goes deaf for a while is found again") {
    faults.disconnect_for(1500ms);
    read_rows(150);
    CHECK(count(amp.events(), DriverEvent::Kind::link_lost) >= 1);
    CHECK(count(amp.events(), DriverEvent::Kind::link_restored) >= 1);
  }
  SECTION("a power cycle: the device is reconfigured and the gap is an event") {
    faults.disconnect_for(400ms, true);
    read_rows(150);
    CHECK(count(amp.events(), DriverEvent::Kind::gap) >= 1);
    CHECK(count(amp.events(), DriverEvent::Kind::link_restored) >= 1);
  }
  amp.stop();
  CHECK(seq.wrong == 0);
  CHECK(seq.out_of_order == 0);
}

TEST_CASE("loopback link faults end in recovery, never in a wrong value") {
  SimulatedRig rig(LinkKind::loopback, {}, sequence_source());
  auto& link = *rig.loopback();
  Driver amp(rig.host(), rig_config(200, 20));
  amp.start_session();
  amp.configure();
  amp.start();
  SequenceCheck seq;
  auto read_rows = [&](std::uint64_t n) {
    const auto until = seq.rows + n;
    while (seq.rows < until) seq.check(amp.read(), amp.events());
  };
  read_rows(40);

  SECTION("corrupted bytes from the device (parity errors at 8E1) are re-read") {
    link.set_faults(Direction::device_to_host, {.corrupt_probability = 2e-3});
    read_rows(600);
    link.set_faults(Direction::device_to_host, {});
    CHECK(link.counters(Direction::device_to_host).corrupted > 0);
    std::string messages;
    for (const auto& e : amp.events()) messages += std::string(to_string(e.kind)) + ": " + e.message + "\n";
    INFO(messages);
    CHECK(count(amp.events(), DriverEvent::Kind::gap) == 0);
  }
  SECTION("dropped and duplicated bytes from the device") {
    link.set_faults(Direction::device_to_host, {.drop_probability = 3e-4, .duplicate_probability = 3e-4});
    read_rows(400);
    link.set_faults(Direction::device_to_host, {});
    CHECK(link.counters(Direction::device_to_host).dropped + link.counters(Direction::device_to_host).duplicated > 0);
  }
  SECTION("corrupted commands are refused by the device and sent again") {
    link.set_faults(Direction::host_to_device, {.corrupt_probability = 5e-3});
    read_rows(300);
    link.set_faults(Direction::host_to_device, {});
  }
  SECTION("delays and forced timeouts") {
    link.set_faults(Direction::device_to_host, {.delay = 30ms});
    read_rows(60);
    link.set_faults(Direction::device_to_host, {});
    link.force_timeouts(End::host, 2);
    read_rows(60);
  }
  SECTION("a cut link is reopened and the acquisition resumed") {
    link.disconnect(300ms);
    read_rows(150);
    CHECK(count(amp.events(), DriverEvent::Kind::link_lost) >= 1);
    CHECK(count(amp.events(), DriverEvent::Kind::link_restored) >= 1);
  }
  amp.stop();
  CHECK(seq.wrong == 0);
  CHECK(seq.out_of_order == 0);
}

TEST_CASE("a link with nothing on it is a clear error naming the port") {
  LoopbackLink link;
  auto config = rig_config();
  config.retries = 1;
  config.reply_timeout = 20ms;
  Driver amp(link.host(), config);
  CHECK_THROWS_WITH(amp.start_session(),
                    Catch::Contains("no SPIDER8 answers EST?") && Catch::Contains("loopback:host"));
}
