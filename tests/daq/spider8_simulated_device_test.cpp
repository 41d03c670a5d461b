// The simulated SPIDER8's state machine, driven line by line with the time passed in: the
// reference's rules (§1-§3) and the §9 assumptions it is built on.
#include <catch2/catch.hpp>
#include <map>
#include <string>

#include "daq/spider8/simulated_device.hpp"

using namespace rheo::daq::spider8;
using namespace std::chrono_literals;
using Clock = SimulatedDevice::Clock;

namespace {

std::string answer(SimulatedDevice& d, const std::string& line, Clock::time_point now) {
  const auto out = d.handle(line, false, now);
  return std::string(out.reply.begin(), out.reply.end());
}

SimulatedDevice device(std::size_t ring_rows = 30000) {
  SimulatorOptions o;
  o.assumptions.ring_rows = ring_rows;
  o.assumptions.settling = 0ms;
  return SimulatedDevice(o, std::make_shared<ConstantSignal>(std::map<int, double>{{0, 0.150}, {1, -20.0}}));
}

}  // namespace

TEST_CASE("reset state: EST? first, everything else refused with 10000 pending (§1, §9.4)") {
  auto d = device();
  const auto t = Clock::now();
  CHECK(answer(d, "IDN?", t) == "?\r\n");
  CHECK(answer(d, "EST?", t) == "10000\r\n");
  CHECK(answer(d, "EST?", t) == "0\r\n");
  CHECK(answer(d, "IDN?", t) == "\"HBM,Spider8-55/01,F00197,P24\"\r\n");
  CHECK(answer(d, "XYZ1", t) == "?\r\n");
  CHECK(answer(d, "EST?", t) == "10003\r\n");
  CHECK(answer(d, "ASA2,352,700", t) == "?\r\n");  // no quarter bridge on a CF channel (§6)
  CHECK(answer(d, "EST?", t) == "10005\r\n");
  CHECK(answer(d, "", t).empty());
}

TEST_CASE("the worked example's setup and block (§8), timed by the device's sample clock") {
  auto d = device();
  auto t = Clock::now();
  answer(d, "EST?", t);
  for (const char* line : {"ACT100,6200", "ASA0,350,700", "ASA1,350,702", "ACT0,6203", "ACT1,6203"})
    CHECK(answer(d, line, t) == "0\r\n");
  CHECK(answer(d, "ICR6308", t) == "10021\r\n");  // the default 150 Hz filter is moved at 100/s (§9.6)
  CHECK(answer(d, "ASF142,941", t) == "0\r\n");
  CHECK(answer(d, "MSV10,1,6100,1", t) == "0\r\n");
  CHECK(answer(d, "MSV?", t + 30ms) == "4,3,0\r\n");
  CHECK(answer(d, "MSV?", t + 200ms) == "6,10,0\r\n");
  const auto block = d.handle("OMB?10", false, t + 200ms).reply;
  REQUIRE(block.size() == 44);
  CHECK(block[2] == 0xE2);
  CHECK(block[3] == 0x04);
  CHECK(block[4] == 0x60);
  CHECK(block[5] == 0xF0);
  CHECK(answer(d, "MSV?", t + 200ms) == "6,0,0\r\n");
}

TEST_CASE("OMB-k puts the rows of the last OMB? back (FMB0)") {
  auto d = device();
  auto t = Clock::now();
  answer(d, "EST?", t);
  answer(d, "ACT100,6200", t);
  answer(d, "ACT0,6203", t);
  answer(d, "ICR6308", t);
  answer(d, "MSV0,1,6100,1", t);
  const auto first = d.handle("OMB?5", false, t + 100ms).reply;
  REQUIRE(first.size() == 14);
  CHECK(answer(d, "OMB-5", t + 100ms) == "0\r\n");
  CHECK(d.handle("OMB?5", false, t + 100ms).reply == first);
  CHECK(answer(d, "MSV?", t + 100ms) == "4,5,0\r\n");
  CHECK(answer(d, "OMB-6", t + 100ms) == "?\r\n");
}

TEST_CASE("a full ring is an overrun: MSV? status 5, EST? 10011 (§9.3)") {
  auto d = device(100);
  auto t = Clock::now();
  answer(d, "EST?", t);
  answer(d, "ACT100,6200", t);
  answer(d, "ACT0,6203", t);
  answer(d, "ICR6308", t);
  answer(d, "MSV0,1,6100,1", t);
  CHECK(answer(d, "MSV?", t + 900ms) == "4,90,0\r\n");
  CHECK(answer(d, "MSV?", t + 1500ms) == "5,100,0\r\n");
  CHECK(answer(d, "EST?", t + 1500ms) == "10011\r\n");
  CHECK(d.overruns() == 1);
}

TEST_CASE("BDR: the reply at the old rate, then a reset at the new one (§1)") {
  auto d = device();
  const auto t = Clock::now();
  answer(d, "EST?", t);
  const auto out = d.handle("BDR1415", false, t);
  CHECK(std::string(out.reply.begin(), out.reply.end()) == "0\r\n");
  REQUIRE(out.switch_to);
  CHECK(out.switch_to->baud == 76800);
  CHECK(d.in_reset_state());
  CHECK(d.accepts_baud(76800));
  CHECK(answer(d, "BDR?", t) == "?\r\n");
}

TEST_CASE("parity errors: EST? answers 10001, anything else is refused (§1 step 2)") {
  auto d = device();
  const auto t = Clock::now();
  const auto est = d.handle("EST?", true, t).reply;
  CHECK(std::string(est.begin(), est.end()) == "10001\r\n");
  const auto idn = d.handle("IDN?", true, t).reply;
  CHECK(std::string(idn.begin(), idn.end()) == "?\r\n");
}

TEST_CASE("signal sources: replay interpolates at index / rate and holds its ends") {
  ReplaySignal replay({{0, {{0.0, 1.0, 3.0}, {0.0, 2.0, -2.0}}}});
  CHECK(replay.mV_per_V(0, 0, 10) == Approx(0.0));
  CHECK(replay.mV_per_V(0, 5, 10) == Approx(1.0));     // t = 0.5 s: halfway from 0 to 2
  CHECK(replay.mV_per_V(0, 20, 10) == Approx(0.0));    // t = 2 s: halfway from 2 to -2
  CHECK(replay.mV_per_V(0, 100, 10) == Approx(-2.0));  // held after the end
  CHECK(replay.mV_per_V(3, 5, 10) == 0.0);             // no trace: 0 mV/V
  CHECK_THROWS_AS(ReplaySignal({{0, {{0.0, 0.0}, {1.0, 2.0}}}}), std::invalid_argument);
  ReplaySignal looped({{1, {{0.0, 1.0}, {0.0, 4.0}}}}, true);
  CHECK(looped.mV_per_V(1, 15, 10) == Approx(2.0));  // t = 1.5 s wraps to 0.5 s
}

TEST_CASE("signal sources: the sequence pattern never repeats within 40001 samples") {
  std::map<int, int> seen;
  for (std::uint64_t k = 0; k < 40001; ++k) ++seen[SequenceSignal::expected_digits(0, k)];
  CHECK(seen.size() == 40001);
  CHECK(SequenceSignal::expected_digits(0, 7) != SequenceSignal::expected_digits(1, 7));
  SequenceSignal s({{0, 3.0}});
  CHECK(s.mV_per_V(0, 9, 100) == Approx(3.0 * SequenceSignal::expected_digits(0, 9) / 25000.0));
}
