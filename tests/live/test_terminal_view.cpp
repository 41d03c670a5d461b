#include <catch2/catch.hpp>
#include <sstream>

#include "live/terminal_view.hpp"

using namespace rheo::live;

TEST_CASE("the status line shows phase, setpoint, repetitions left, time to steady and the plan's progress") {
  const StatusFrame work{"work", 120, 2, 3, 9, 24, 12.4, ""};
  CHECK(render_status_line(work, std::nullopt, 24) ==
        "work     120.0 rpm  rep 2/3 (1 left)  steady in 12 s  [#########---------------] 9/24  37%");

  const StatusFrame tare{"tare", 5, 3, 3, 47, 48, 75.0, ""};
  CHECK(render_status_line(tare, std::nullopt, 10) ==
        "tare       5.0 rpm  rep 3/3 (0 left)  steady in 1m15s  [#########-] 47/48  97%");

  const StatusFrame unknown{"work", 300, 1, 3, 0, 48, std::nullopt, ""};
  CHECK(render_status_line(unknown, std::nullopt, 8) ==
        "work     300.0 rpm  rep 1/3 (2 left)  steady in --  [--------] 0/48   0%");
}

TEST_CASE("a prompt shows the live bed height and what the operator is asked to do") {
  const StatusFrame prompt{"prompt", 0, 1, 3, 0, 48, std::nullopt, "Set the bed height to 4.00 mm"};
  const SampleFrame latest{12.5, 0.9, 0.3, 4.0123, 0.1};
  CHECK(render_status_line(prompt, latest, 8) ==
        "prompt     0.0 rpm  rep 1/3 (2 left)  steady in --  [--------] 0/48   0%  δ 4.012 mm  Set the bed height to "
        "4.00 mm");
  const StatusFrame done{"done", 0, 3, 3, 48, 48, std::nullopt, "plan complete"};
  CHECK(render_status_line(done, latest, 8) ==
        "done       0.0 rpm  rep 3/3 (0 left)  steady in --  [########] 48/48 100%  plan complete");
  const StatusFrame idle{"idle", 0, 0, 0, 0, 0, std::nullopt, ""};
  CHECK(render_status_line(idle, std::nullopt, 4) == "idle       0.0 rpm  rep -/-  steady in --  [----] 0/0   0%");
}

TEST_CASE("progress bar fills by completed steps and never overflows") {
  CHECK(render_progress_bar(0, 4, 8) == "[--------]");
  CHECK(render_progress_bar(1, 4, 8) == "[##------]");
  CHECK(render_progress_bar(3, 4, 8) == "[######--]");
  CHECK(render_progress_bar(9, 4, 8) == "[########]");
  CHECK(render_progress_bar(3, 0, 4) == "[----]");
}

TEST_CASE("in a log the terminal view writes a line per step and per event, not per tick") {
  LiveFeed feed;
  std::ostringstream out;
  TerminalView view(feed, out, {.ansi = false, .bar_width = 4});
  feed.publish_status({"work", 60, 1, 2, 0, 4, 10.0, ""});
  feed.publish_status({"work", 60, 1, 2, 0, 4, 9.0, ""});  // only the estimate ticks: no new line
  view.refresh();
  feed.publish_event("steady", "work 60.0 rpm recorded");
  feed.publish_point({60, 1, 74.6, 4054.2, 8047.6, 0.50378});
  feed.publish_status({"work", 120, 1, 2, 1, 4, 10.0, ""});
  view.refresh();
  view.stop();
  CHECK(out.str() ==
        "work      60.0 rpm  rep 1/2 (1 left)  steady in 10 s  [----] 0/4   0%\n"
        "point  rep 1  60.0 rpm  γ̇ 74.60 1/s  τ 4054.2 Pa  σn 8047.6 Pa  τ/σn 0.504\n"
        "[steady] work 60.0 rpm recorded\n"
        "work     120.0 rpm  rep 1/2 (1 left)  steady in 10 s  [#---] 1/4  25%\n");
}

TEST_CASE("on a terminal the status line is redrawn in place and events print above it") {
  LiveFeed feed;
  std::ostringstream out;
  TerminalView view(feed, out, {.ansi = true, .bar_width = 4});
  feed.publish_status({"tare", 60, 2, 2, 2, 4, 3.0, ""});
  view.refresh();
  view.refresh();  // nothing new: nothing written
  feed.publish_event("fault", "amplifier link lost");
  view.refresh();
  feed.publish_status({"stopped", 0, 2, 2, 2, 4, std::nullopt, "amplifier link lost"});
  view.stop();
  const std::string tare_line = "   60.0 rpm  rep 2/2 (0 left)  steady in 3 s  [##--] 2/4  50%";
  CHECK(out.str() ==
        "\r\x1b[2K\x1b[33mtare   \x1b[0m" + tare_line +
            "\r\x1b[2K[fault] amplifier link lost\n"
            "\r\x1b[2K\x1b[33mtare   \x1b[0m" +
            tare_line +
            "\r\x1b[2K\x1b[1;31mstopped\x1b[0m    0.0 rpm  rep 2/2 (0 left)  steady in --  [##--] 2/4  50%  "
            "amplifier link lost\n");
}

TEST_CASE("the terminal line keeps the newest sample for its δ and counts no drops for the rest") {
  LiveFeed feed;
  std::ostringstream out;
  TerminalView view(feed, out, {.ansi = false, .bar_width = 4});
  std::vector<SampleFrame> samples(5000);
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i] = {0.001 * static_cast<double>(i), 0, 0, 4.0, 0};
  samples.back().delta_mm = 4.0456;
  feed.publish_samples(samples);
  feed.publish_status({"prompt", 0, 1, 1, 0, 2, std::nullopt, "Set the bed height"});
  view.refresh();
  CHECK(out.str() ==
        "prompt     0.0 rpm  rep 1/1 (0 left)  steady in --  [----] 0/2   0%  δ 4.046 mm  Set the bed height\n");
  CHECK(feed.dropped_frames() == 0);
}
