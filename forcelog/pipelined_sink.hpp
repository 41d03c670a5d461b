#pragma once
// A RowSink that hands the rows on to another sink on a thread of its own, so that the reader
// parses the next blocks while the other sink (the reduction) takes the last ones: on two cores a
// read and a reduction cost about the longer of the two instead of their sum.
//
// The other sink sees exactly what it would see without the pipeline: begin() at once, then
// expect_rows() and every block in file order, each a copy that lives for its rows() call. What
// it throws is kept and thrown again to the reader's thread, at the next block handed in or at
// finish(); a reader that fails itself calls finish_after(its error), which lets the other sink
// take the blocks already handed in first, so that whichever failure comes first in the file is
// the one thrown, as it would be on one thread.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "forcelog/force_log.hpp"
#include "forcelog/read.hpp"

namespace rheo::forcelog {

class PipelinedSink final : public RowSink {
 public:
  // `depth`: blocks in flight at most (each a copy of the reader's block, a few hundred kB).
  explicit PipelinedSink(RowSink& inner, std::size_t depth = 4);
  // Stops the other thread; blocks not yet taken are dropped.
  ~PipelinedSink() override;
  PipelinedSink(const PipelinedSink&) = delete;
  PipelinedSink& operator=(const PipelinedSink&) = delete;

  void begin(const ForceLog& header) override;
  void expect_rows(std::size_t rows, std::uint64_t bytes) override;
  void rows(const RowBlock& block) override;
  bool keeps_text() const override { return inner_.keeps_text(); }

  // After the reader's last block: waits until the other sink has taken every block, and throws
  // what it threw.
  void finish();
  // After the reader failed with `error`: the other sink takes the blocks handed in before it;
  // then its own failure, which came earlier in the file, or else `error` is thrown.
  [[noreturn]] void finish_after(std::exception_ptr error);

 private:
  // One block's columns, owned; or, with `expect`, the expect_rows() call.
  struct Owned {
    bool expect = false;
    std::size_t first_row = 0, rows = 0;
    std::uint64_t bytes = 0;
    std::vector<double> t_s, Fn_N, Ft_N, delta_mm, n_rpm, setpoint_rpm;
    std::vector<Phase> phase;
    std::vector<std::int32_t> rep;
    std::vector<TextColumn> extra;
    // The block as the other sink reads it: spans of these columns.
    RowBlock view() const;
  };

  void push(Owned item);
  Owned spare();
  void work();
  void stop_and_join(bool drop_queued);

  RowSink& inner_;
  std::size_t depth_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Owned> queue_;
  std::vector<Owned> spares_;  // taken blocks, their memory reused
  bool closing_ = false, drop_ = false;
  std::exception_ptr failure_;  // what the other sink threw
  std::thread worker_;
};

}  // namespace rheo::forcelog
