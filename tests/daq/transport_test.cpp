#include <fcntl.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "daq/transport/device_endpoint.hpp"
#include "daq/transport/loopback.hpp"
#include "daq/transport/paced_transport.hpp"
#include "daq/transport/pty.hpp"
#include "daq/transport/serial_transport.hpp"
#include "daq/transport/tcp_transport.hpp"

using namespace rheo::daq;
using namespace std::chrono_literals;

namespace {

std::vector<std::uint8_t> read_exactly(Transport& t, std::size_t n, std::chrono::milliseconds timeout = 2000ms) {
  std::vector<std::uint8_t> out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::uint8_t buf[512];
  while (out.size() < n && std::chrono::steady_clock::now() < deadline) {
    const auto got = t.read_some(std::span{buf, std::min(sizeof buf, n - out.size())}, 50ms);
    out.insert(out.end(), buf, buf + got);
  }
  return out;
}

std::vector<std::uint8_t> every_byte_value() {
  std::vector<std::uint8_t> all(256);
  std::iota(all.begin(), all.end(), std::uint8_t{0});
  return all;
}

}  // namespace

TEST_CASE("character framing: 11 bits at 8E1, 10 at 8N1") {
  CHECK(bits_per_character({9600, 8, Parity::even, 1}) == 11);
  CHECK(bits_per_character({9600, 8, Parity::none, 1}) == 10);
  CHECK(characters_per_second({76800, 8, Parity::even, 1}) == Approx(6981.818).epsilon(1e-6));
  CHECK(to_string(SerialSettings{76800, 8, Parity::even, 1}) == "76800-8E1");
}

TEST_CASE("pty: the slave opens like a serial port and carries every byte value raw, both ways") {
  PtyMaster master;
  SerialTransport host(master.slave_path(), {9600, 8, Parity::even, 1});
  const auto all = every_byte_value();
  host.write(all);
  CHECK(read_exactly(master, 256) == all);
  master.write(all);
  CHECK(read_exactly(host, 256) == all);

  SECTION("the simulator sees the host's character format") {
    auto peer = master.peer_settings();
    REQUIRE(peer);
    CHECK(peer->baud == 9600);
    CHECK(peer->parity == Parity::even);
    host.configure({76800, 8, Parity::none, 1});
    peer = master.peer_settings();
    CHECK(peer->baud == 76800);
    CHECK(peer->parity == Parity::none);
  }
  SECTION("the host can close and reopen the slave; stale input is discarded") {
    master.write(std::string_view{"stale"});
    std::this_thread::sleep_for(20ms);
    host.reopen();
    master.write(std::string_view{"0\r\n"});
    CHECK(read_exactly(host, 3) == std::vector<std::uint8_t>{'0', '\r', '\n'});
  }
  SECTION("a read with nothing to read times out with 0") {
    std::uint8_t b[4];
    CHECK(host.read_some(b, 20ms) == 0);
  }
}

namespace {
std::vector<std::string> link_notes;
void keep_link_note(const std::string& note) { link_notes.push_back(note); }
}  // namespace

TEST_CASE("pty: the serial transport accepts the rig's 9600-7E1 on a pty slave, keeps 8 data bits, says so once") {
  link_notes.clear();
  set_link_note_sink(keep_link_note);
  PtyMaster master;
  {
    SerialTransport host(master.slave_path(), {9600, 7, Parity::even, 1});  // threw EINVAL before
    CHECK(host.describe() == "pty:" + master.slave_path() + "@9600-7E1");
    auto peer = master.peer_settings();
    REQUIRE(peer);
    CHECK(peer->data_bits == 8);  // what the pty carries
    CHECK(peer->parity == Parity::even);
    CHECK(peer->baud == 9600);
    host.write(
        std::string_view{"\x04"
                         "01C50\x05"});  // a LECOM read: 7-bit characters arrive unchanged
    CHECK(read_exactly(master, 7) == std::vector<std::uint8_t>{0x04, '0', '1', 'C', '5', '0', 0x05});
    host.configure({19200, 7, Parity::odd, 2});
    host.reopen();
    peer = master.peer_settings();
    CHECK(peer->parity == Parity::odd);
    CHECK(peer->baud == 19200);
    CHECK(peer->stop_bits == 2);
  }
  set_link_note_sink(nullptr);
  REQUIRE(link_notes.size() == 1);  // once per transport, not per configure or reopen
  CHECK_THAT(link_notes[0],
             Catch::Contains(master.slave_path() + " is a pty") &&
                 Catch::Contains("9600-7E1 is accepted as asked (its 7-bit characters travel in 8-bit bytes)"));
}

TEST_CASE("pty: is_pty_slave tells a pty slave from other character devices") {
  PtyMaster master;
  const int slave = ::open(master.slave_path().c_str(), O_RDWR | O_NOCTTY);
  REQUIRE(slave >= 0);
  CHECK(is_pty_slave(slave));
  ::close(slave);
  const int null = ::open("/dev/null", O_RDWR);
  REQUIRE(null >= 0);
  CHECK_FALSE(is_pty_slave(null));  // a character device, major 1
  ::close(null);
}

TEST_CASE("open_transport names its endpoint in errors") {
  CHECK_THROWS_WITH(open_transport("/dev/does-not-exist-rheo", {}), Catch::Contains("/dev/does-not-exist-rheo"));
  CHECK_THROWS_WITH(open_transport("tcp:localhost", {}), Catch::Contains("tcp:HOST:PORT"));
  CHECK_THROWS_AS(open_device_endpoint("udp:5"), std::invalid_argument);
}

TEST_CASE("tcp: a host connects to a served port, closing it is a LinkError on the device side") {
  auto endpoint = open_device_endpoint("tcp:0");
  const auto address = endpoint->address();
  REQUIRE(address.starts_with("tcp:127.0.0.1:"));
  auto host = open_transport(address, {});
  auto device = endpoint->accept(2000ms);
  REQUIRE(device);
  const auto all = every_byte_value();
  host->write(all);
  CHECK(read_exactly(*device, 256) == all);
  device->write(all);
  CHECK(read_exactly(*host, 256) == all);
  host->close();
  std::uint8_t b[4];
  CHECK_THROWS_AS(device->read_some(b, 500ms), LinkError);
}

TEST_CASE("loopback: faults do what they say") {
  LoopbackLink link{7};
  const std::vector<std::uint8_t> hello{'E', 'S', 'T', '?', '\n'};

  SECTION("clean link delivers in order") {
    link.host().write(hello);
    CHECK(read_exactly(link.device(), 5) == hello);
  }
  SECTION("drop everything") {
    link.set_faults(Direction::host_to_device, {.drop_probability = 1.0});
    link.host().write(hello);
    CHECK(read_exactly(link.device(), 5, 100ms).empty());
    CHECK(link.counters(Direction::host_to_device).dropped == 5);
  }
  SECTION("duplicate everything") {
    link.set_faults(Direction::device_to_host, {.duplicate_probability = 1.0});
    link.device().write(std::string_view{"0\n"});
    CHECK(read_exactly(link.host(), 4) == std::vector<std::uint8_t>{'0', '0', '\n', '\n'});
  }
  SECTION("corrupt one chosen byte") {
    link.corrupt_byte(Direction::host_to_device, 1);
    link.host().write(hello);
    CHECK(read_exactly(link.device(), 5) == std::vector<std::uint8_t>{'E', 'S' ^ 1, 'T', '?', '\n'});
  }
  SECTION("the receiving UART counts a flipped bit at 8E1 and every lost byte") {
    link.corrupt_byte(Direction::device_to_host, 0);
    link.device().write(std::string_view{"0\r\n"});
    CHECK(read_exactly(link.host(), 3).front() == ('0' ^ 1));
    CHECK(link.host().line_errors() == 1);
    link.set_faults(Direction::device_to_host, {.drop_probability = 1.0});
    link.device().write(std::string_view{"ab"});
    CHECK(link.host().line_errors() == 3);
    CHECK(link.device().line_errors() == 0);
  }
  SECTION("without parity a flipped bit goes unnoticed, as on a real 8N1 line") {
    link.host().configure({9600, 8, Parity::none, 1});
    link.corrupt_byte(Direction::device_to_host, 0);
    link.device().write(std::string_view{"0"});
    CHECK(read_exactly(link.host(), 1).front() == ('0' ^ 1));
    CHECK(link.host().line_errors() == 0);
  }
  SECTION("delay holds bytes back") {
    link.set_faults(Direction::host_to_device, {.delay = 80ms});
    link.host().write(hello);
    std::uint8_t b[8];
    CHECK(link.device().read_some(b, 10ms) == 0);
    CHECK(read_exactly(link.device(), 5) == hello);
  }
  SECTION("forced timeouts leave the bytes queued") {
    link.force_timeouts(End::host, 2);
    link.device().write(std::string_view{"0\r\n"});
    std::uint8_t b[8];
    CHECK(link.host().read_some(b, 5ms) == 0);
    CHECK(link.host().read_some(b, 5ms) == 0);
    CHECK(link.host().read_some(b, 5ms) == 3);
  }
  SECTION("disconnect: LinkError on both ends until the outage ends and the host reopens") {
    link.disconnect(100ms);
    std::uint8_t b[8];
    CHECK_THROWS_AS(link.host().write(hello), LinkError);
    CHECK_THROWS_AS(link.device().read_some(b, 5ms), LinkError);
    CHECK_THROWS_AS(link.host().reopen(), LinkError);
    std::this_thread::sleep_for(120ms);
    link.host().reopen();
    CHECK(link.connected());
    link.host().write(hello);
    CHECK(read_exactly(link.device(), 5) == hello);
  }
  SECTION("the peer's character format is visible to the device end") {
    link.host().configure({19200, 8, Parity::none, 1});
    CHECK(link.device().peer_settings()->parity == Parity::none);
    CHECK(link.device().peer_settings()->baud == 19200);
  }
  SECTION("the endpoint hands the device end out again after a reconnect") {
    auto& endpoint = link.device_endpoint();
    CHECK(endpoint.accept(10ms) != nullptr);
    CHECK(endpoint.accept(10ms) == nullptr);
    link.disconnect(0ms);
    CHECK(endpoint.accept(50ms) != nullptr);
  }
}

TEST_CASE("paced writes take at least the line time of the bytes") {
  LoopbackLink link;
  PacedTransport paced(std::make_unique<detail::TransportRef>(link.device()));
  paced.configure({9600, 8, Parity::none, 1});  // 960 bytes/s
  const std::vector<std::uint8_t> block(192, 0x55);
  const auto start = std::chrono::steady_clock::now();
  paced.write(block);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  // The last 32-byte chunk leaves at once; the 160 bytes before it take 166 ms of line time.
  CHECK(elapsed >= 160ms);
  CHECK(read_exactly(link.host(), 192) == block);
}
