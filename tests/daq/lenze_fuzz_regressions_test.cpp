// Replays every input kept in fuzz/regressions/lenze_codec/ and fuzz/regressions/lenze_sim/
// (crashes found by libFuzzer, once fixed, and the seeds) through the same invariant checks as
// the fuzz targets.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz/lenze_codec_check.hpp"
#include "fuzz/lenze_sim_check.hpp"

namespace {
template <class Check>
int replay(const char* folder, Check check) {
  std::filesystem::path dir = std::filesystem::path(RHEO_SOURCE_DIR) / "fuzz/regressions" / folder;
  REQUIRE(std::filesystem::is_directory(dir));
  int replayed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    INFO(entry.path().string());
    CHECK_NOTHROW(check(bytes.data(), bytes.size()));
    ++replayed;
  }
  return replayed;
}
}  // namespace

TEST_CASE("lenze codec fuzz regressions replay cleanly", "[lenze][fuzz]") {
  CHECK(replay("lenze_codec", rheo::fuzz::check_lenze_codec) >= 2);
}

TEST_CASE("lenze simulator fuzz regressions replay cleanly", "[lenze][fuzz]") {
  CHECK(replay("lenze_sim", rheo::fuzz::check_lenze_simulator) >= 3);
}
