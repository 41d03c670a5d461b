// End to end: the built `rheo serve spider8` serves a pty, `rheo spider8 read` reads rows from it.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace {

const std::string rheo = std::string(RHEO_BINARY_DIR) + "/app/rheo";

// `rheo serve spider8 ...` in the background; its first line of standard output is the address.
class SimProcess {
 public:
  explicit SimProcess(std::vector<std::string> args) {
    int out[2];
    REQUIRE(::pipe(out) == 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    args.insert(args.begin(), {rheo, "serve", "spider8"});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    REQUIRE(posix_spawn(&pid_, rheo.c_str(), &actions, nullptr, argv.data(), environ) == 0);
    posix_spawn_file_actions_destroy(&actions);
    ::close(out[1]);
    std::string line;
    char c = 0;
    pollfd p{out[0], POLLIN, 0};
    while (::poll(&p, 1, 5000) > 0 && ::read(out[0], &c, 1) == 1 && c != '\n') line += c;
    ::close(out[0]);
    address = line;
  }
  ~SimProcess() {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  std::string address;

 private:
  pid_t pid_ = 0;
};

struct Run {
  int status = -1;
  std::string out;
};

Run run(const std::string& command) {
  Run r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  REQUIRE(p != nullptr);
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, p)) > 0) r.out.append(buffer, n);
  r.status = ::pclose(p);
  return r;
}

// The rows on standard output; driver events ("spider8: warning ...") and link notes ("rheo:
// /dev/pts/3 is a pty ...") go to standard error, which run() merges.
std::vector<std::vector<double>> csv_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.starts_with("spider8:") || line.starts_with("rheo:")) continue;
    std::vector<double> fields;
    std::istringstream fs(line);
    std::string f;
    while (std::getline(fs, f, ',')) fields.push_back(std::stod(f));
    rows.push_back(fields);
  }
  return rows;
}

}  // namespace

TEST_CASE("rheo spider8 read streams rows from rheo serve spider8 over a pty") {
  SimProcess sim({"--link", "pty", "--seed", "3", "--noise", "0", "--constant", "0=0.15,1=-0.48,2=40"});
  REQUIRE(sim.address.starts_with("/dev/pts/"));

  const auto probe = run(rheo + " spider8 probe --port " + sim.address);
  CHECK(probe.status == 0);
  CHECK_THAT(probe.out,
             Catch::Contains("HBM,Spider8-55/01,F00197,P24") && Catch::Contains("SR55 carrier-frequency module"));

  const auto read =
      run(rheo + " spider8 read --port " + sim.address +
          " --channels 0,1,2 --rate 50 --count 12 --range-mVV 3,3,125 --bridge full,full,full --baud 76800 --csv");
  REQUIRE(read.status == 0);
  const auto rows = csv_rows(read.out);
  REQUIRE(rows.size() == 12);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    REQUIRE(rows[i].size() == 4);
    CHECK(rows[i][0] == static_cast<double>(i));
    CHECK(rows[i][1] == Approx(0.15));
    CHECK(rows[i][2] == Approx(-0.48));
    CHECK(rows[i][3] == Approx(40.0));
  }

  SECTION("with a profile the columns are in N, N and mm") {
    const auto phys = run(rheo + " spider8 read --port " + sim.address + " --count 3 --csv --profile opalinski-2016");
    REQUIRE(phys.status == 0);
    const auto prow = csv_rows(phys.out);
    REQUIRE(prow.size() == 3);
    CHECK(prow[0][1] == Approx(30.0));  // 200 N * 0.15 mV/V / 1 mV/V
    CHECK(prow[0][2] == Approx(-96.0));
    CHECK(prow[0][3] == Approx(5.0));  // 10 mm * 40 / 80
  }
  SECTION("a request the device cannot honour exits non-zero with the reason") {
    const auto bad = run(rheo + " spider8 read --port " + sim.address + " --channels 0 --rate 55 --count 1");
    CHECK(bad.status != 0);
    CHECK_THAT(bad.out, Catch::Contains("sample rate 55"));
  }
}

namespace {
std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}
}  // namespace

TEST_CASE("spider8 cli: rheo spider8 probe on the pty of rheo serve spider8 at the rig's 8E1, then at 76800 baud") {
  SimProcess sim({"--link", "pty"});
  REQUIRE(sim.address.starts_with("/dev/pts/"));
  const auto probe = run(rheo + " spider8 probe --port " + sim.address + " --baud 76800");
  INFO(probe.out);
  CHECK(probe.status == 0);
  CHECK_THAT(probe.out, Catch::Contains("HBM,Spider8-55/01,F00197,P24") &&
                            Catch::Contains("link      pty:" + sim.address + "@76800-8E1"));
  // Said once, although the baud switch configures the line a second time.
  CHECK(count_of(probe.out, sim.address + " is a pty") == 1);
  CHECK_THAT(probe.out, Catch::Contains("9600-8E1 is accepted as asked"));
}

TEST_CASE("rheo serve spider8 serves on TCP too") {
  SimProcess sim({"--link", "tcp:0", "--noise", "0", "--constant", "0=1.5"});
  REQUIRE(sim.address.starts_with("tcp:127.0.0.1:"));
  const auto read = run(rheo + " spider8 read --port " + sim.address + " --channels 0 --rate 100 --count 5 --csv");
  REQUIRE(read.status == 0);
  const auto rows = csv_rows(read.out);
  std::size_t good = 0;
  for (const auto& r : rows)
    if (r.size() == 2 && r[1] == Approx(1.5)) ++good;
  CHECK(good == 5);
}

TEST_CASE("no device on the port is a clear error") {
  const auto r = run(rheo + " spider8 probe --port /dev/does-not-exist-rheo");
  CHECK(r.status != 0);
  CHECK_THAT(r.out, Catch::Contains("rheo: error:") && Catch::Contains("/dev/does-not-exist-rheo"));
}
