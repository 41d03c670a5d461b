// Replays every input kept under fuzz/regressions/spider8*/ through the libFuzzer entry point
// (compiled here without libFuzzer): a crash found once stays fixed. The target aborts on a
// broken invariant, so a regression fails this test.
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

TEST_CASE("fuzz regression inputs of the SPIDER8 codec still pass") {
  const std::filesystem::path root = std::filesystem::path(RHEO_SOURCE_DIR) / "fuzz" / "regressions";
  std::size_t replayed = 0;
  for (const auto& dir : std::filesystem::directory_iterator(root)) {
    if (!dir.is_directory() || !dir.path().filename().string().starts_with("spider8")) continue;
    for (const auto& file : std::filesystem::directory_iterator(dir.path())) {
      std::ifstream in(file.path(), std::ios::binary);
      const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      INFO(file.path().string());
      CHECK(LLVMFuzzerTestOneInput(bytes.data(), bytes.size()) == 0);
      ++replayed;
    }
  }
  CHECK(replayed >= 8);
}
