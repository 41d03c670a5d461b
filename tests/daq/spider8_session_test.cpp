// The documented session (configure 3 channels at 50 Hz, stream 100 rows) against hand-written
// byte fixtures taken from the protocol reference (§1 start sequence, §3 commands, §5 block,
// §8 worked example): every byte the driver sends is compared with the fixture, and the fixture's
// replies are what it gets back.
#include <catch2/catch.hpp>
#include <deque>
#include <string>
#include <vector>

#include "daq/spider8/driver.hpp"

using namespace rheo::daq;
using namespace rheo::daq::spider8;
using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

Bytes hex(const std::string& h) {
  Bytes out;
  for (std::size_t i = 0; i + 1 < h.size();) {
    if (h[i] == ' ') {
      ++i;
      continue;
    }
    out.push_back(static_cast<std::uint8_t>(std::stoi(h.substr(i, 2), nullptr, 16)));
    i += 2;
  }
  return out;
}

// One row of the fixture: ch0 = 1250 (E2 04), ch1 = -4000 (60 F0), ch2 = 8000 (40 1F).
Bytes fifty_row_block() {
  Bytes b = hex("23 30");
  for (int r = 0; r < 50; ++r) {
    const auto row = hex("E2 04 60 F0 40 1F");
    b.insert(b.end(), row.begin(), row.end());
  }
  const auto end = hex("0D 0A");
  b.insert(b.end(), end.begin(), end.end());
  return b;
}

struct Exchange {
  Bytes host;
  Bytes device;
};

// A transport that plays a fixed script: each write must be the next expected host line.
class ScriptedTransport final : public Transport {
 public:
  explicit ScriptedTransport(std::vector<Exchange> script) : script_(script.begin(), script.end()) {}
  void write(std::span<const std::uint8_t> bytes) override {
    const Bytes got(bytes.begin(), bytes.end());
    if (script_.empty()) {
      mismatches.push_back("unexpected extra command '" + std::string(got.begin(), got.end()) + "'");
      return;
    }
    if (got != script_.front().host)
      mismatches.push_back("expected '" + std::string(script_.front().host.begin(), script_.front().host.end()) +
                           "', got '" + std::string(got.begin(), got.end()) + "'");
    replies_.insert(replies_.end(), script_.front().device.begin(), script_.front().device.end());
    script_.pop_front();
  }
  using Transport::write;
  std::size_t read_some(std::span<std::uint8_t> buffer, std::chrono::milliseconds) override {
    std::size_t n = 0;
    while (n < buffer.size() && !replies_.empty()) {
      buffer[n++] = replies_.front();
      replies_.pop_front();
    }
    return n;
  }
  void configure(const SerialSettings& s) override {
    settings_ = s;
    formats.push_back(to_string(s));
  }
  SerialSettings settings() const override { return settings_; }
  void discard_input() override { replies_.clear(); }
  void reopen() override {}
  void close() override {}
  std::string describe() const override { return "script"; }
  std::size_t remaining() const { return script_.size(); }

  std::vector<std::string> mismatches;
  std::vector<std::string> formats;

 private:
  std::deque<Exchange> script_;
  std::deque<std::uint8_t> replies_;
  SerialSettings settings_;
};

}  // namespace

TEST_CASE("documented session: 3 channels at 50 Hz, 100 rows, byte for byte") {
  const Bytes ok = hex("30 0D 0A");  // "0" CR LF (§8)
  const Bytes block = fifty_row_block();
  REQUIRE(block.size() == 2 * 150 + 4);
  std::vector<Exchange> script{
      {hex("45 53 54 3F 0A"), hex("31 30 30 30 30 0D 0A")},  // EST? -> 10000 (§8)
      {text("BDR1415\n"), ok},                               // to 76800 baud [ITOM codes]
      {text("EST?\n"), text("10000\r\n")},                   // reset after BDR (§1)
      {text("IDN?\n"), text("\"HBM,Spider8-55/01,F00197,P24\"\r\n")},
      {text("AID?\n"), text("0,5051,1,5051,2,5052,3,5052,4,5053,5,5054,6,5050,7,5050,8,5055,9,5056\r\n")},
      {text("STP\n"), ok},
      {text("ACT100,6200\n"), ok},
      {hex("41 53 41 30 2C 33 35 30 2C 37 30 30 0A"), ok},  // ASA0,350,700 (§8)
      {text("ASA1,350,700\n"), ok},
      {text("ASA2,350,702\n"), ok},
      {text("ACT0,6203\n"), ok},
      {text("ACT1,6203\n"), ok},
      {text("ACT2,6203\n"), ok},
      {text("ICR6305\n"), ok},        // 50 /s (§4)
      {text("ASF142,935\n"), ok},     // Bessel, 5 Hz (§4)
      {text("MSV0,1,6100,1\n"), ok},  // continuous (§8)
      {text("MSV?\n"), text("4,50,0\r\n")},
      {hex("4F 4D 42 3F 35 30 0A"), block},  // OMB?50
      {text("MSV?\n"), text("4,50,0\r\n")},
      {text("OMB?50\n"), block},
      {text("STP\n"), ok},
  };
  ScriptedTransport link(script);
  DriverConfig config;
  config.channels = {{0, "full", 3, Calibration{"normal_force", "N", 200, 1.0, 0}},
                     {1, "full", 3, Calibration{"tangential_force", "N", 200, 1.0, 0}},
                     {2, "full", 125, Calibration{"bed_height", "mm", 10, 80.0, 0}}};
  config.sample_rate_hz = 50;
  config.filter = "bessel";
  config.cutoff_hz = 5;
  config.operating_baud = 76800;
  config.assumptions.after_baud_switch = 0ms;
  Driver amp(link, config);

  const auto id = amp.start_session();
  CHECK(id.firmware == "P24");
  amp.configure();
  amp.start();
  std::vector<SampleBlock> blocks;
  std::size_t rows = 0;
  while (rows < 100) {
    blocks.push_back(amp.read());
    rows += blocks.back().rows;
  }
  amp.stop();

  CHECK(link.mismatches.empty());
  for (const auto& m : link.mismatches) INFO(m);
  CHECK(link.remaining() == 0);
  CHECK(link.formats == std::vector<std::string>{"9600-8E1", "76800-8E1"});
  REQUIRE(blocks.size() == 2);
  CHECK(blocks[0].first_sample == 0);
  CHECK(blocks[1].first_sample == 50);
  CHECK(blocks[1].time_s(49) == Approx(99.0 / 50.0));
  const auto& b = blocks[1];
  CHECK(b.raw[b.at(49, 0)] == 1250);
  CHECK(b.raw[b.at(49, 1)] == -4000);
  CHECK(b.raw[b.at(49, 2)] == 8000);
  CHECK(b.mV_per_V[b.at(0, 0)] == Approx(0.150));   // 3 * 1250 / 25000 (§8)
  CHECK(b.mV_per_V[b.at(0, 1)] == Approx(-0.480));  // 3 * -4000 / 25000
  CHECK(b.mV_per_V[b.at(0, 2)] == Approx(40.0));    // 125 * 8000 / 25000
  CHECK(b.physical[b.at(0, 0)] == Approx(30.0));    // 200 N * 0.150 / 1.0
  CHECK(b.physical[b.at(0, 1)] == Approx(-96.0));
  CHECK(b.physical[b.at(0, 2)] == Approx(5.0));  // 10 mm * 40 / 80
  CHECK(amp.events().empty());
}

TEST_CASE("a refused setup command is a typed error carrying the device's meaning") {
  std::vector<Exchange> script{
      {text("EST?\n"), text("0\r\n")},
      {text("IDN?\n"), text("\"HBM,Spider8-55/01,F00197,P24\"\r\n")},
      {text("AID?\n"), text("0,5051,1,5051,2,5052,3,5052,4,5053,5,5054,6,5050,7,5050,8,5055,9,5056\r\n")},
      {text("STP\n"), text("0\r\n")},
      {text("ACT100,6200\n"), text("0\r\n")},
      {text("ASA0,350,700\n"), text("?\r\n")},
      {text("EST?\n"), text("10013\r\n")},
  };
  ScriptedTransport link(script);
  DriverConfig config;
  config.channels = {{0, "full", 3, {}}};
  config.operating_baud = 9600;
  Driver amp(link, config);
  amp.start_session();
  try {
    amp.configure();
    FAIL("a refused ASA went unnoticed");
  } catch (const Refused& e) {
    CHECK(e.code() == 10013);
    CHECK(e.command() == "ASA0,350,700");
    CHECK(std::string(e.what()) == "SPIDER8 refused 'ASA0,350,700': measuring range error (EST? 10013)");
  }
  CHECK(link.mismatches.empty());
}

TEST_CASE("filter-moved and tare warnings are events, not errors (§2)") {
  std::vector<Exchange> script{
      {text("EST?\n"), text("0\r\n")},
      {text("IDN?\n"), text("\"HBM,Spider8-55/01,F00197,P24\"\r\n")},
      {text("AID?\n"), text("0,5051,1,5051,2,5052,3,5052,4,5053,5,5054,6,5050,7,5050,8,5055,9,5056\r\n")},
      {text("STP\n"), text("0\r\n")},
      {text("ACT100,6200\n"), text("0\r\n")},
      {text("ASA0,350,700\n"), text("0\r\n")},
      {text("ACT0,6203\n"), text("0\r\n")},
      {text("ICR6308\n"), text("10025\r\n")},
      {text("ASF142,941\n"), text("0\r\n")},
      {text("TAR\n"), text("10022\r\n")},
      {text("TAV?0\n"), text("26001\r\n")},
  };
  ScriptedTransport link(script);
  DriverConfig config;
  config.channels = {{0, "full", 3, {}}};
  config.sample_rate_hz = 100;
  config.cutoff_hz = 10;
  config.operating_baud = 9600;
  Driver amp(link, config);
  amp.start_session();
  amp.configure();
  amp.tare();
  REQUIRE(amp.events().size() == 2);
  CHECK(amp.events()[0].kind == DriverEvent::Kind::warning);
  CHECK_THAT(amp.events()[0].message, Catch::Contains("filter frequency moved") && Catch::Contains("10025"));
  CHECK_THAT(amp.events()[1].message, Catch::Contains("tare"));
  CHECK(link.mismatches.empty());
}
