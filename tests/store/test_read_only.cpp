// Opening a store read-only: the stores committed to the repository (the bundled emulator's
// training and check runs) are read without a byte of them changing and without -wal or -shm
// files beside them; writes are refused; what cannot be read is named.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/sha256.hpp"
#include "store/store.hpp"
#include "tests/store/temp_dir.hpp"

using namespace rheo;

namespace {

std::string bytes_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  REQUIRE(in);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// SQLite's file header, bytes 18 and 19: 1 = rollback journal, 2 = WAL.
int journal_version(const std::filesystem::path& file) {
  const auto bytes = bytes_of(file);
  REQUIRE(bytes.size() > 100);
  CHECK(bytes[18] == bytes[19]);
  return bytes[18];
}

const std::filesystem::path stores = RHEO_SOURCE_DIR "/examples/emulator/stores";

}  // namespace

TEST_CASE("the committed stores are in rollback-journal mode, so reading them needs no -shm file", "[store]") {
  for (const auto* name : {"opalinski-2016-train.sqlite", "opalinski-2016-check.sqlite"}) {
    INFO(name);
    CHECK(journal_version(stores / name) == 1);  // sqlite3 FILE "PRAGMA journal_mode = DELETE" makes it so
  }
}

TEST_CASE("a store opened read-only is left byte for byte and gets no -wal or -shm file", "[store]") {
  test::TempDir dir;
  const auto copy = dir.path / "train.sqlite";
  std::filesystem::copy_file(stores / "opalinski-2016-train.sqlite", copy);
  const auto before = rheo::sha256_hex(bytes_of(copy));
  {
    auto db = store::Store::open(copy, {.read_only = true});
    CHECK(db.list_simulations().size() == 31);  // the training sweep's stored runs
    CHECK_THROWS_AS(db.begin_run({.rig = "opalinski-2016", .material = "semolina"}), store::StoreError);
  }
  CHECK(rheo::sha256_hex(bytes_of(copy)) == before);
  CHECK_FALSE(std::filesystem::exists(dir.path / "train.sqlite-wal"));
  CHECK_FALSE(std::filesystem::exists(dir.path / "train.sqlite-shm"));
}

TEST_CASE("read-only: a store in WAL mode is read too, a missing file is named, nothing is created", "[store]") {
  test::TempDir dir;
  const auto file = dir.path / "live.sqlite";
  {
    auto db = store::Store::open(file);  // a store as a live run leaves it: WAL mode
    db.begin_run({.rig = "opalinski-2016", .material = "semolina"});
  }
  CHECK(journal_version(file) == 2);
  CHECK(store::Store::open(file, {.read_only = true}).list_runs().size() == 1);
  const auto missing = dir.path / "missing.sqlite";
  CHECK_THROWS_WITH(store::Store::open(missing, {.read_only = true}),
                    Catch::Contains(missing.string()) && Catch::Contains("no such store"));
  CHECK_FALSE(std::filesystem::exists(missing));
}
