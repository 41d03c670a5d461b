// The live page in a real browser: headless Chromium loads it from a WebView fed by a synthetic
// run, and the DOM it dumps must show the values that came over the WebSocket. A screenshot is
// left in the build directory for people to look at. Exit 77 (ctest: skipped) without Chromium.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

#include "headless_chromium.hpp"
#include "live/synthetic_run.hpp"
#include "live/web_view.hpp"

namespace fs = std::filesystem;
using namespace rheo::live;
using namespace rheo::testing;

int main() {
  if (!fs::exists(chromium)) {
    std::cout << "SKIP: " << chromium << " is absent; the live page was NOT tested in a browser "
              << "(apt-get install chromium)\n";
    return 77;
  }
  const fs::path out_dir = fs::path(RHEO_BINARY_DIR) / "test-output" / "live";
  fs::create_directories(out_dir);

  // Three repetitions' worth of a short plan, published at once so the page opens mid-run with
  // history to draw, then one last sample whose values the page must show.
  LiveFeed feed;
  SyntheticRun run(feed, {.speeds_rpm = {10, 30, 60, 100, 150, 200, 250, 300},
                          .reps = 2,
                          .dwell_s = 6,
                          .prompt_s = 3,
                          .sample_rate_hz = 200,
                          .seed = 7,
                          .repeat = false});
  // A repetition is prompt 3 s, 8 speeds x 6 s, prompt 3 s, 8 tare speeds x 6 s = 102 s; stop
  // 2.5 s into the fifth tare speed of repetition 2, when all 16 working points are in.
  run.advance(102 + 3 + 48 + 3 + 4 * 6 + 2.5);
  const auto points = run.points_published();
  // Near what the tare gives at 150 rpm, and away from rounding ties so toFixed and fmt agree;
  // 50 ms on, so that the feed's 20 ms history decimation keeps it.
  const SampleFrame last{run.time_s() + 0.05, 0.4012, 0.3651, 7.9994, 149.96};
  feed.publish_samples(std::span(&last, 1));

  WebView view(feed, 0);
  std::cout << "live page at " << view.url() << " with " << points << " reduced points published\n";

  const auto dom = dump_dom_with_feed(view.url(), out_dir / "chromium-profile-dom");
  std::ofstream(out_dir / "page-dom.html") << dom;
  check(text_of(dom, "fn-latest") == "0.40", "F_n shows " + text_of(dom, "fn-latest") + " N");
  check(text_of(dom, "ft-latest") == "0.37", "F_t shows " + text_of(dom, "ft-latest") + " N");
  check(text_of(dom, "delta-latest") == "7.999", "δ shows " + text_of(dom, "delta-latest") + " mm");
  check(text_of(dom, "n-latest") == "150.0", "n shows " + text_of(dom, "n-latest") + " rpm");
  check(text_of(dom, "setpoint") == "150.0", "setpoint shows " + text_of(dom, "setpoint") + " rpm");
  check(text_of(dom, "progress-text").starts_with("28 / 32 steps"), "plan shows " + text_of(dom, "progress-text"));
  check(text_of(dom, "points-count") == std::to_string(points),
        "reduced points shown: " + text_of(dom, "points-count") + " of " + std::to_string(points));
  check(text_of(dom, "phase") == "tare", "phase shows " + text_of(dom, "phase"));
  check(text_of(dom, "rep") == "2 / 2", "repetition shows " + text_of(dom, "rep"));
  check(text_of(dom, "conn-text") == "live", "connection shows " + text_of(dom, "conn-text"));
  const auto body_at = dom.find("id=\"points-body\"");
  const std::string body =
      body_at == std::string::npos ? std::string() : dom.substr(body_at, dom.find("</tbody>", body_at) - body_at);
  const std::regex row("<tr[ >]");
  const auto rows = std::distance(std::sregex_iterator(body.begin(), body.end(), row), std::sregex_iterator());
  check(rows == static_cast<long>(points), fmt::format("points table has {} rows", rows));

  const fs::path png = out_dir / "page.png";
  const auto [width, height] = take_screenshot(view.url(), png, out_dir / "chromium-profile-shot");
  const auto bytes = fs::exists(png) ? fs::file_size(png) : 0;
  check(width == 1280 && height == 900, fmt::format("screenshot is a {}x{} PNG", width, height));
  // A blank 1280x900 page compresses to a few kB; charts, text and tables take far more.
  check(bytes > 40'000, fmt::format("screenshot has {} bytes", bytes));
  std::cout << "screenshot: " << png.string() << "\n";

  view.stop();
  fs::remove_all(out_dir / "chromium-profile-dom");
  std::cout << (failures == 0 ? "PASS" : "FAILED") << ": live page in headless Chromium\n";
  return failures == 0 ? 0 : 1;
}
