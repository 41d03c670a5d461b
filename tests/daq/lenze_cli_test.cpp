// The real binary: `rheo lenze set-speed` against `rheo serve lenze --link tcp:0`, ended normally,
// by SIGINT, by SIGTERM and by kill -9; afterwards the simulated drive is asked over LECOM whether
// it is inhibited. Also the speed the program reports, with and without slip compensation.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "daq/lenze/driver.hpp"
#include "daq/transport/transport.hpp"

extern char** environ;

namespace {

using namespace rheo::daq::lenze;
using namespace std::chrono_literals;

const std::string rheo_binary = std::string(RHEO_BINARY_DIR) + "/app/rheo";

class Child {
 public:
  explicit Child(const std::vector<std::string>& args) {
    int fds[2];
    REQUIRE(pipe(fds) == 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    out_ = fds[0];
    REQUIRE(rc == 0);
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // The next line of output, or nullopt after `timeout`.
  std::optional<std::string> line(std::chrono::milliseconds timeout = 5000ms) {
    auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      auto nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string l = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        all_ += l + "\n";
        return l;
      }
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char chunk[512];
      ssize_t n = read(out_, chunk, sizeof chunk);
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  // Reads lines until one contains `text`; returns it.
  std::optional<std::string> line_with(const std::string& text, std::chrono::milliseconds timeout = 10000ms) {
    auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      auto l = line(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
      if (!l) return std::nullopt;
      if (l->find(text) != std::string::npos) return l;
    }
    return std::nullopt;
  }
  void signal(int sig) { kill(pid_, sig); }
  // Exit status (or 128 + signal), reading the rest of the output meanwhile.
  int wait(std::chrono::milliseconds timeout = 10000ms) {
    auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      while (line(50ms)) {
      }
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        while (line(50ms)) {
        }
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
    }
    FAIL("child did not exit in time; output so far:\n" << all_);
    return -1;
  }
  const std::string& output() const { return all_; }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  std::string buffer_;
  std::string all_;
};

std::string profile_path() { return std::string(RHEO_SOURCE_DIR) + "/hw-profiles/opalinski-2016.toml"; }

// The default profile with one line replaced, written next to the test binary.
std::string patched_profile(const std::string& from, const std::string& to, const std::string& name) {
  std::ifstream in(profile_path());
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  s.replace(at, from.size(), to);
  std::string path = std::string(RHEO_BINARY_DIR) + "/tests/daq/" + name + ".toml";
  std::ofstream(path) << s;
  return path;
}

struct Sim {
  Child process;
  std::string port;
  explicit Sim(std::vector<std::string> extra, const std::string& link = "tcp:0")
      : process([&] {
          std::vector<std::string> a{rheo_binary, "serve", "lenze", "--link", link};
          a.insert(a.end(), extra.begin(), extra.end());
          return a;
        }()) {
    auto first = process.line();
    REQUIRE(first);
    port = *first;
    REQUIRE(port.rfind(link == "pty" ? "/dev/pts/" : "tcp:", 0) == 0);
  }
  // Asks the simulated drive over LECOM, as a second host would.
  template <class F>
  void query(F&& f) {
    auto link = rheo::daq::open_transport(port, rheo::daq::SerialSettings{9600, 7, rheo::daq::Parity::even, 1});
    DriverConfig o;
    o.address = 1;
    o.retries = 3;
    o.reply_timeout = 200ms;
    Driver d(*link, o);
    f(d);
  }
};

Child set_speed(const Sim& sim, double rpm, double hold_s, const std::string& profile = profile_path()) {
  return Child({rheo_binary, "lenze", "set-speed", "--port", sim.port, "--rpm", std::to_string(rpm), "--hold",
                std::to_string(hold_s), "--profile", profile});
}

void check_inhibited_by_host(Sim& sim) {
  sim.query([](Driver& d) {
    CHECK(d.read_number("controller_enable") == 0);
    StatusWord s = d.status();
    CHECK(s.pulse_inhibit);
    CHECK(s.controller_state == 3);  // operation inhibited, not tripped
    CHECK(d.output_frequency_hz() == 0);
  });
}

double reported_error_pct(const std::string& line) {
  std::smatch m;
  REQUIRE(std::regex_search(line, m, std::regex("error ([-+][0-9.]+) %")));
  return std::stod(m[1]);
}

}  // namespace

TEST_CASE("cli: normal end of set-speed leaves the drive inhibited", "[lenze][cli][safety]") {
  REQUIRE(std::filesystem::exists(rheo_binary));
  Sim sim({"--profile", profile_path()});
  Child run = set_speed(sim, 100, 1.5);
  CHECK(run.wait() == 0);
  INFO(run.output());
  CHECK_THAT(run.output(), Catch::Contains("actual speed:") && Catch::Contains("drive inhibited (C0040 = 0 ACKed)"));
  check_inhibited_by_host(sim);
}

TEST_CASE("cli: SIGINT and SIGTERM during set-speed leave the drive inhibited", "[lenze][cli][safety]") {
  int sig = GENERATE(SIGINT, SIGTERM);
  Sim sim({"--profile", profile_path()});
  Child run = set_speed(sim, 100, 30);
  REQUIRE(run.line_with("enabled drive 01"));
  REQUIRE(run.line_with("t="));  // turning and polled
  run.signal(sig);
  int status = run.wait(5000ms);
  INFO(run.output());
  CHECK(status == 1);
  CHECK_THAT(run.output(), Catch::Contains("stopped by signal " + std::to_string(sig)) &&
                               Catch::Contains("inhibited (C0040 = 0 ACKed)"));
  check_inhibited_by_host(sim);
}

TEST_CASE("cli: kill -9 of the host: the drive's monitoring trips CE0 and inhibits", "[lenze][cli][safety]") {
  Sim sim({"--profile", profile_path()});  // the profile asks for a 1 s watchdog
  Child run = set_speed(sim, 100, 30);
  REQUIRE(run.line_with("t="));
  run.signal(SIGKILL);
  CHECK(run.wait(5000ms) == 128 + SIGKILL);
  auto trip = sim.process.line_with("tripped=1", 3000ms);
  REQUIRE(trip);
  CHECK_THAT(*trip, Catch::Contains("fault=CE0") && Catch::Contains("running=0"));
  sim.query([](Driver& d) {
    CHECK(d.current_fault() == 61);
    StatusWord s = d.status();
    CHECK(s.pulse_inhibit);
    CHECK(s.controller_state == 8);
  });
}

TEST_CASE("cli: set-speed reports the speed under load honestly", "[lenze][cli][speed]") {
  SECTION("drive slip compensation on: within 0.5 %") {
    Sim sim({"--profile", profile_path(), "--load-Nm", "6.12"});  // 0.8 of rated motor torque
    Child run = set_speed(sim, 100, 2.0);
    CHECK(run.wait() == 0);
    auto line = run.output().substr(run.output().find("actual speed:"));
    INFO(run.output());
    CHECK(std::abs(reported_error_pct(line)) < 0.5);
  }
  SECTION("no compensation: the slip shows as a speed error of about -14 %") {
    std::string profile =
        patched_profile("slip_compensation = true", "slip_compensation = false", "lenze-no-slip-comp");
    Sim sim({"--profile", profile, "--load-Nm", "6.12"});
    Child run = set_speed(sim, 100, 2.0, profile);
    CHECK(run.wait() == 0);
    INFO(run.output());
    CHECK_THAT(run.output(), Catch::Contains("slip not compensated"));
    auto line = run.output().substr(run.output().find("actual speed:"));
    CHECK(reported_error_pct(line) == Approx(-14.4).margin(0.5));  // 72 of 500 motor rpm
  }
}

TEST_CASE("cli: status, read and write", "[lenze][cli]") {
  Sim sim({"--profile", profile_path()});
  Child write({rheo_binary, "lenze", "write", "--port", sim.port, "--code", "C0011", "--value", "55"});
  CHECK(write.wait() == 0);
  CHECK_THAT(write.output(), Catch::Contains("C0011 max_frequency = 55: ACK"));
  Child read({rheo_binary, "lenze", "read", "--port", sim.port, "--code", "C0011"});
  CHECK(read.wait() == 0);
  CHECK_THAT(read.output(), Catch::Contains("C0011 max_frequency = 55 Hz"));
  Child status({rheo_binary, "lenze", "status", "--port", sim.port});
  CHECK(status.wait() == 0);
  INFO(status.output());
  CHECK_THAT(status.output(), Catch::Contains("output frequency: 0.00 Hz") &&
                                  Catch::Contains("controller inhibited, pulses off") &&
                                  Catch::Contains("current fault:    noEr"));
  Child unknown({rheo_binary, "lenze", "read", "--port", sim.port, "--code", "C0999"});
  CHECK(unknown.wait() == 1);
  CHECK_THAT(unknown.output(), Catch::Contains("has no code C0999"));
}

namespace {
std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}
}  // namespace

// What a new user does first: `rheo serve lenze` (a pty by default) and `rheo lenze status` on it,
// with the rig's own profile (9600-7E1). A pty carries bytes, not a character format: the
// transport accepts 7E1 there and says so once. The same over TCP, where there is no UART at all.
TEST_CASE(
    "lenze cli: rheo lenze status and set-speed on rheo serve lenze with the rig's 7E1 profile, on a pty and on TCP",
    "[lenze][cli]") {
  const std::string link = GENERATE(std::string("pty"), std::string("tcp:0"));
  INFO("link " << link);
  Sim sim({"--profile", profile_path()}, link);
  Child status({rheo_binary, "lenze", "status", "--port", sim.port, "--profile", profile_path()});
  CHECK(status.wait() == 0);
  INFO(status.output());
  CHECK_THAT(status.output(), Catch::Contains("output frequency: 0.00 Hz") &&
                                  Catch::Contains("controller inhibited, pulses off") &&
                                  Catch::Contains("current fault:    noEr"));
  CHECK_THAT(status.output(), !Catch::Contains("cannot set"));
  if (link == "pty") {
    CHECK_THAT(status.output(), Catch::Contains("drive 01 on pty:" + sim.port + "@9600-7E1"));
    CHECK(count_of(status.output(), sim.port + " is a pty") == 1);
    CHECK_THAT(status.output(),
               Catch::Contains("9600-7E1 is accepted as asked (its 7-bit characters travel in 8-bit bytes)"));
  } else {
    CHECK(count_of(status.output(), "is a pty") == 0);
  }
  Child run = set_speed(sim, 100, 1.5);
  CHECK(run.wait() == 0);
  INFO(run.output());
  CHECK_THAT(run.output(), Catch::Contains("actual speed:") && Catch::Contains("drive inhibited (C0040 = 0 ACKed)"));
  check_inhibited_by_host(sim);
}
