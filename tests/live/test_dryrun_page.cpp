// The live page of a real dry run in a real browser: the run engine and the real drivers against
// the simulated rig, observed through live::RunFeed into a WebView; then headless Chromium opens
// the page and must show the run's end: phase done, the whole plan, and one reduced point per
// working speed and repetition with the values RunFeed computed. Exit 77 (ctest: skipped) without
// Chromium. The screenshot is left in <build>/test-output/live/dryrun-page.png.
#include <filesystem>
#include <iostream>

#include "headless_chromium.hpp"
#include "live/run_feed.hpp"
#include "live/web_view.hpp"
#include "rig/simulated_rig.hpp"
#include "run/auto_operator.hpp"
#include "run/engine.hpp"
#include "tests/run/short_plan.hpp"

namespace fs = std::filesystem;
using namespace rheo;
using namespace rheo::testing;

int main() {
  if (!fs::exists(chromium)) {
    std::cout << "SKIP: " << chromium << " is absent; the dry-run page was NOT tested in a browser\n";
    return 77;
  }
  const fs::path out_dir = fs::path(RHEO_BINARY_DIR) / "test-output" / "live";
  fs::create_directories(out_dir);
  const auto profile = profile::load_profile(fs::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
  rig::SimulatedRigOptions options;
  options.time_scale = 50;
  options.seed = 11;
  rig::SimulatedRig rig(profile, options);
  const auto db_path = out_dir / "dryrun-page.sqlite";
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db_path.string() + suffix);
  auto db = store::Store::open(db_path);
  auto amp = daq::open_transport(rig.profile().amplifier.link.port, daq::serial_settings(rig.profile().amplifier.link));
  auto drive = daq::open_transport(rig.profile().drive.link.port, daq::serial_settings(rig.profile().drive.link));
  run::AutoOperator op(rig, testing::test_prompt_s);
  const auto plan = run::parse_plan(testing::short_plan_toml(2), "page.toml");

  live::LiveFeed feed;
  live::WebView view(feed, 0);
  live::RunFeed run_feed(feed, rig.profile(), /*with_tare=*/true);
  run::EngineOptions engine_options;
  engine_options.device_clock_scale = options.time_scale;
  const auto outcome = run::execute_plan(plan, rig.profile(), *amp, *drive, db, op, &run_feed, engine_options);
  check(outcome.status == store::ExitStatus::success, "the dry run completed: " + outcome.reason);
  const auto steps = run::expand_plan(plan).size();
  std::cout << "live page at " << view.url() << " after a dry run of " << steps << " steps, "
            << run_feed.points_published() << " points\n";
  check(run_feed.points_published() == 4,
        fmt::format("{} points published (2 speeds x 2 repetitions)", run_feed.points_published()));

  const auto dom = dump_dom_with_feed(view.url(), out_dir / "chromium-profile-dryrun");
  std::ofstream(out_dir / "dryrun-page-dom.html") << dom;
  check(text_of(dom, "phase") == "done", "phase shows " + text_of(dom, "phase"));
  check(text_of(dom, "rep") == "2 / 2", "repetition shows " + text_of(dom, "rep"));
  check(text_of(dom, "progress-text").starts_with(fmt::format("{} / {} steps", steps, steps)),
        "plan shows " + text_of(dom, "progress-text"));
  check(text_of(dom, "points-count") == "4", "reduced points shown: " + text_of(dom, "points-count"));
  check(text_of(dom, "setpoint") == "150.0", "setpoint shows " + text_of(dom, "setpoint"));
  check(text_of(dom, "conn-text") == "live", "connection shows " + text_of(dom, "conn-text"));

  const fs::path png = out_dir / "dryrun-page.png";
  const auto [width, height] = take_screenshot(view.url(), png, out_dir / "chromium-profile-dryrun-shot");
  check(width == 1280 && height == 900, fmt::format("screenshot is a {}x{} PNG", width, height));
  std::cout << "screenshot: " << png.string() << "\n";
  view.stop();
  fs::remove_all(out_dir / "chromium-profile-dryrun");
  std::cout << (failures == 0 ? "PASS" : "FAILED") << ": dry-run page in headless Chromium\n";
  return failures == 0 ? 0 : 1;
}
