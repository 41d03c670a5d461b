#pragma once
// Headless Chromium for the live-page tests: run it on a URL, read element texts from the DOM it
// dumps, check a screenshot's size. Each check prints "ok" or "FAIL" and counts failures.
#include <fmt/format.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

namespace rheo::testing {

namespace fs = std::filesystem;

inline constexpr const char* chromium = "/usr/bin/chromium";
inline int failures = 0;

inline void check(bool ok, const std::string& what) {
  std::cout << (ok ? "ok    " : "FAIL  ") << what << "\n";
  if (!ok) ++failures;
}

inline std::string run_chromium(const std::string& args, const fs::path& profile_dir) {
  fs::remove_all(profile_dir);
  fs::create_directories(profile_dir);
  const std::string command = fmt::format(
      "timeout 90 {} --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync --disable-dev-shm-usage "
      "--user-data-dir={} {} 2>{}",
      chromium, profile_dir.string(), args, (profile_dir / "stderr.txt").string());
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[65536];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  const int status = ::pclose(pipe);
  if (status != 0) {
    std::cout << "chromium exited with " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1) << "; its stderr:\n";
    std::ifstream err(profile_dir / "stderr.txt");
    std::cout << err.rdbuf() << "\n";
  }
  return out;
}

// The text of the element with this id in a DOM dump, or "(missing)".
inline std::string text_of(const std::string& dom, const std::string& id) {
  const std::regex pattern("id=\"" + id + "\"[^>]*>([^<]*)<");
  std::smatch match;
  return std::regex_search(dom, match, pattern) ? match[1].str() : std::string("(missing)");
}

// The DOM of `url` once the page has taken in the server's hello and at least one frame (its
// "messages-count" is 2 or more; the server sends the hello at once and its first frame one frame
// interval later, in real time), trying up to `attempts` times. Why: --virtual-time-budget runs
// the page's clock ahead whenever nothing is pending, and a WebSocket that is open but waiting for
// the server's next frame is not pending, so on a busy machine the dump can come before the first
// frame (seen 22 Dec 2026: the connection "live", every field still empty). A page that never
// takes in a frame still fails, after the last attempt, on the values the caller checks.
inline std::string dump_dom_with_feed(const std::string& url, const fs::path& profile_dir, int attempts = 3) {
  std::string dom;
  for (int attempt = 1; attempt <= attempts; ++attempt) {
    dom = run_chromium(fmt::format("--virtual-time-budget=4000 --dump-dom {}", url), profile_dir);
    const auto messages = text_of(dom, "messages-count");
    if (messages.size() > 1 || (messages.size() == 1 && messages[0] >= '2' && messages[0] <= '9')) break;
    std::cout << "note  attempt " << attempt << ": the page had taken in no frame of the feed when Chromium dumped it"
              << (attempt < attempts ? "; again\n" : "\n");
  }
  return dom;
}

// Width and height from a PNG's IHDR chunk, or 0 x 0 if it is not a PNG.
inline std::pair<unsigned, unsigned> png_size(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<unsigned char> head(24);
  in.read(reinterpret_cast<char*>(head.data()), 24);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(signature, signature + 8, head.begin())) return {0, 0};
  auto be32 = [&](std::size_t at) {
    return (unsigned{head[at]} << 24) | (unsigned{head[at + 1]} << 16) | (unsigned{head[at + 2]} << 8) | head[at + 3];
  };
  return {be32(16), be32(20)};
}

// A 1280x900 screenshot of `url` into `png` (replaced); returns its width and height (0 x 0 if
// Chromium wrote none).
inline std::pair<unsigned, unsigned> take_screenshot(const std::string& url, const fs::path& png,
                                                     const fs::path& profile_dir) {
  fs::remove(png);
  run_chromium(fmt::format("--virtual-time-budget=4000 --hide-scrollbars --window-size=1280,900 --screenshot={} {}",
                           png.string(), url),
               profile_dir);
  fs::remove_all(profile_dir);
  return png_size(png);
}

}  // namespace rheo::testing
