// PipelinedSink: the other sink sees what it would see on one thread (the same blocks in the same
// order, the same values), and of two failures the one earlier in the file is thrown.
#include <bit>
#include <catch2/catch.hpp>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "forcelog/pipelined_sink.hpp"
#include "forcelog/read.hpp"
#include "forcelog/write.hpp"
#include "generated_log.hpp"

using namespace rheo;

namespace {

// Records each block's place and a fingerprint of its values; throws at block `fail_at` (counted
// from 1; 0 never), as a sink of its own might.
class Recorder final : public forcelog::RowSink {
 public:
  explicit Recorder(int fail_at = 0) : fail_at_(fail_at) {}
  void begin(const forcelog::ForceLog& header) override { columns = header.columns.size(); }
  void expect_rows(std::size_t rows, std::uint64_t) override { expected = rows; }
  void rows(const forcelog::RowBlock& block) override {
    if (++blocks == fail_at_) throw std::runtime_error("the sink's own failure at block " + std::to_string(blocks));
    std::uint64_t h = 1469598103934665603ULL;
    const auto mix = [&](std::uint64_t x) { h = (h ^ x) * 1099511628211ULL; };
    for (std::size_t i = 0; i < block.rows; ++i) {
      for (double v :
           {block.t_s[i], block.Fn_N[i], block.Ft_N[i], block.delta_mm[i], block.n_rpm[i], block.setpoint_rpm[i]})
        mix(std::bit_cast<std::uint64_t>(v));
      mix(static_cast<std::uint64_t>(block.phase[i]));
      mix(static_cast<std::uint64_t>(block.rep[i]));
      for (const auto& text : block.extra)
        for (char c : text[i]) mix(static_cast<unsigned char>(c));
    }
    seen.push_back({block.first_row, block.rows, h});
  }
  struct Seen {
    std::size_t first_row, rows;
    std::uint64_t hash;
    bool operator==(const Seen&) const = default;
  };
  std::vector<Seen> seen;
  std::size_t columns = 0, expected = 0;
  int blocks = 0;

 private:
  int fail_at_;
};

std::string csv_of(std::size_t rows) {
  std::ostringstream out;
  forcelog::write_forcelog(test::generated_log(rows, 7), out);
  return out.str();
}

// read_forcelog_rows into `sink` through a pipeline, as reduce_forcelog_file uses it.
void read_pipelined(const std::string& csv, forcelog::RowSink& sink) {
  std::istringstream in(csv);
  forcelog::PipelinedSink pipeline(sink, 2);
  try {
    (void)forcelog::read_forcelog_rows(in, "log.csv", pipeline);
  } catch (...) {
    pipeline.finish_after(std::current_exception());
  }
  pipeline.finish();
}

}  // namespace

TEST_CASE("a pipelined sink is given the blocks one thread would give it, in order", "[forcelog]") {
  const std::string csv = csv_of(20000);
  Recorder direct, piped;
  std::istringstream in(csv);
  (void)forcelog::read_forcelog_rows(in, "log.csv", direct);
  read_pipelined(csv, piped);
  REQUIRE(direct.seen.size() > 5);
  CHECK(piped.seen == direct.seen);
  CHECK(piped.columns == direct.columns);
  CHECK(piped.expected == direct.expected);
}

TEST_CASE("a pipelined reader's error is the one thread's, after the same blocks", "[forcelog][errors]") {
  std::string csv = csv_of(20000);
  // A non-number for Fn_N near the end (row 15 000).
  std::size_t at = csv.find("\nt_s,");
  for (int i = 0; i < 15001; ++i) at = csv.find('\n', at + 1);
  const std::size_t field = csv.find(',', at + 1) + 1;
  csv.replace(field, csv.find(',', field) - field, "1.2.3");
  Recorder direct, piped;
  std::string direct_error, piped_error;
  try {
    std::istringstream in(csv);
    (void)forcelog::read_forcelog_rows(in, "log.csv", direct);
  } catch (const InputError& e) {
    direct_error = e.what();
  }
  try {
    read_pipelined(csv, piped);
  } catch (const InputError& e) {
    piped_error = e.what();
  }
  REQUIRE_THAT(direct_error, Catch::Contains("Fn_N"));
  CHECK(piped_error == direct_error);
  CHECK(piped.seen == direct.seen);
}

TEST_CASE("the other sink's failure, earlier in the file, is thrown before a later read error", "[forcelog][errors]") {
  std::string csv = csv_of(20000);
  std::size_t at = csv.find("\nt_s,");
  for (int i = 0; i < 15001; ++i) at = csv.find('\n', at + 1);
  csv.replace(csv.find(',', at + 1) + 1, 1, "x");  // a read error at row 15 000, block 8
  Recorder fails_early(3);                         // the sink's failure at block 3
  CHECK_THROWS_WITH(read_pipelined(csv, fails_early), "the sink's own failure at block 3");
  CHECK(fails_early.seen.size() == 2);  // and nothing after it was taken
  // Without the read error, the same failure, thrown at finish() or at a later block.
  Recorder fails_at_seven(7);
  CHECK_THROWS_WITH(read_pipelined(csv_of(20000), fails_at_seven), "the sink's own failure at block 7");
  CHECK(fails_at_seven.seen.size() == 6);
}
