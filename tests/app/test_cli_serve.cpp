// `rheo serve spider8|lenze` is the name of the simulated devices' command (`rheo simulate` is
// the DEM); the old `rheo sim` says where it went. The devices served are tested end to end in
// tests/daq/*_cli_test.cpp.
#include <catch2/catch.hpp>

#include "run_command.hpp"

using Catch::Matchers::Contains;
using rheo::test::rheo_binary;
using rheo::test::run_command;

TEST_CASE("rheo serve lists both simulated devices, and rheo sim names its new name") {
  const auto help = run_command(rheo_binary() + " serve --help");
  CHECK(help.exit_status == 0);
  CHECK_THAT(help.out, Contains("spider8") && Contains("lenze"));

  const auto old = run_command(rheo_binary() + " sim spider8 --link pty");
  CHECK(old.exit_status == 1);
  CHECK_THAT(old.err, Contains("rheo serve spider8|lenze"));
  CHECK(old.out.empty());  // nothing was served

  const auto top = run_command(rheo_binary() + " --help");
  CHECK_THAT(top.out, Contains("serve"));
  CHECK_THAT(top.out, !Contains(" sim "));  // the old name is hidden
}
