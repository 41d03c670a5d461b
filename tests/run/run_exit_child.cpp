// Test-only (test_exit_hooks.cpp): a run of the real engine against a simulated rig that lives in
// the parent process, ended mid-run once the cell is steady at its first speed by
//   exit       std::exit(42): the Lenze safety's atexit hook must inhibit the drive
//   terminate  std::terminate(): its terminate hook must inhibit the drive, then abort
//   _Exit      std::_Exit(43): no hook can run (the control: the drive stays enabled)
// The profile's watchdog is switched off here, so that the drive's own communication monitoring
// cannot be what stops it.
//
//   run_exit_child PROFILE AMPLIFIER_PORT DRIVE_PORT PLAN DB exit|terminate|_Exit
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "daq/transport/transport.hpp"
#include "profile/rig_profile.hpp"
#include "run/engine.hpp"
#include "run/plan.hpp"
#include "store/store.hpp"

using namespace rheo;

namespace {

class ReadyOperator final : public run::Operator {
 public:
  bool prompt_done(const run::Step&, double elapsed_s, double) override { return elapsed_s >= 1.0; }
};

class ExitWhenSteady final : public run::RunObserver {
 public:
  explicit ExitWhenSteady(std::string how) : how_(std::move(how)) {}
  void on_event(run::EventKind kind, const std::string& message) override {
    if (kind != run::EventKind::steady) return;
    std::fprintf(stderr, "run_exit_child: steady (%s); now %s\n", message.c_str(), how_.c_str());
    std::fflush(stderr);
    if (how_ == "exit") std::exit(42);
    if (how_ == "terminate") std::terminate();
    std::_Exit(43);
  }

 private:
  std::string how_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: run_exit_child PROFILE AMPLIFIER_PORT DRIVE_PORT PLAN DB exit|terminate|_Exit\n");
    return 2;
  }
  const std::string how = argv[6];
  if (how != "exit" && how != "terminate" && how != "_Exit") {
    std::fprintf(stderr, "run_exit_child: unknown way out '%s'\n", how.c_str());
    return 2;
  }
  try {
    auto rig = profile::load_profile(argv[1]);
    rig.amplifier.link.port = argv[2];
    rig.drive.link.port = argv[3];
    rig.drive.watchdog_s = 0;  // no communication monitoring: only the exit hooks can inhibit
    const auto plan = run::load_plan(argv[4]);
    auto db = store::Store::open(argv[5]);
    auto amp = daq::open_transport(rig.amplifier.link.port, daq::serial_settings(rig.amplifier.link));
    auto drive = daq::open_transport(rig.drive.link.port, daq::serial_settings(rig.drive.link));
    ReadyOperator op;
    ExitWhenSteady observer(how);
    const auto outcome = run::execute_plan(plan, rig, *amp, *drive, db, op, &observer);
    std::fprintf(stderr, "run_exit_child: the run ended before it was steady: %s\n", outcome.reason.c_str());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_exit_child: %s\n", e.what());
    return 4;
  }
}
