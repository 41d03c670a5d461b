// bench/lenze_poll: how often the host can poll the Lenze drive, set beside the ceiling the line
// itself imposes.
//
//   lenze_poll [--reads N] [--baud B]
//
// Prints:
//   codec        encode a RECEIVE, encode the reply, decode it (no I/O): microseconds per telegram
//   loopback     Driver::read(C0050) against the simulated drive on the in-process loopback
//   pty          the same over a pty (kernel round trip, the simulator's turnaround set to 0)
//   wire         the time the characters alone take on a real line at B baud, 7E1 (10 bits each)
// Each line gives the mean and the 99th percentile of N reads.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "daq/lenze/device_server.hpp"
#include "daq/lenze/driver.hpp"
#include "daq/lenze/simulated_device.hpp"
#include "daq/transport/device_endpoint.hpp"
#include "daq/transport/loopback.hpp"

namespace {

using namespace rheo::daq::lenze;
using Clock = std::chrono::steady_clock;

void report(const char* what, std::vector<double> us) {
  std::sort(us.begin(), us.end());
  double mean = 0;
  for (double u : us) mean += u;
  mean /= static_cast<double>(us.size());
  double p99 = us[static_cast<std::size_t>(0.99 * static_cast<double>(us.size() - 1))];
  fmt::print("{:<9} mean {:9.1f} us   p99 {:9.1f} us   {:8.0f} reads/s\n", what, mean, p99, 1e6 / mean);
}

std::vector<double> time_reads(rheo::daq::DeviceEndpoint& endpoint, rheo::daq::Transport& host, int reads) {
  SimulatedDrive drive(SimulatorOptions{}, CodeTable{});
  std::atomic<bool> stop{false};
  ServerOptions serve;
  serve.reply_delay = std::chrono::milliseconds(0);
  std::thread server([&] { DeviceServer(drive, serve).run(endpoint, stop); });
  DriverConfig o;
  Driver d(host, o);
  std::vector<double> us;
  for (int i = 0; i < reads; ++i) {
    auto t0 = Clock::now();
    d.read({50});
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  stop = true;
  server.join();
  return us;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Lenze LECOM poll rate: codec, loopback, pty, and the wire ceiling"};
  int reads = 2000;
  double baud = 9600;
  app.add_option("--reads", reads, "reads per measurement")->capture_default_str();
  app.add_option("--baud", baud, "line rate for the wire ceiling")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::vector<double> codec;
  for (int i = 0; i < reads; ++i) {
    auto t0 = Clock::now();
    Bytes request = encode(ReadRequest{1, {50}});
    Bytes reply = encode(Reply{ReplyKind::value, {50}, Value::decimal(25.3 + i * 1e-4)});
    ReplyDecoder decoder;
    if (decoder.feed(reply) != ReplyDecoder::Status::complete || request.size() != 6) return 1;
    codec.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  report("codec", codec);

  {
    rheo::daq::LoopbackLink link(1);
    report("loopback", time_reads(link.device_endpoint(), link.host(), reads));
  }
  {
    auto pty = rheo::daq::open_device_endpoint("pty");
    auto host =
        rheo::daq::open_transport(pty->address(), rheo::daq::SerialSettings{9600, 8, rheo::daq::Parity::even, 1});
    report("pty", time_reads(*pty, *host, reads));
  }
  // RECEIVE of C0050 is 6 characters, the reply "STX 5 0 2 5 . 3 ETX BCC" 9; 7E1 = 10 bits each.
  double wire_us = (6 + 9) * 10 / baud * 1e6;
  fmt::print("{:<9} {:9.1f} us for a 15-character read at {} baud 7E1 ({:.0f} reads/s at most)\n", "wire", wire_us,
             baud, 1e6 / wire_us);
  return 0;
}
