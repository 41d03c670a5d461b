#pragma once
// Reader of rheo-forcelog/1. Every problem is a rheo::InputError naming the file, the line, the
// column or key, and what was expected; nothing is dropped unless asked for, and then counted.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <istream>
#include <span>
#include <string>

#include "forcelog/force_log.hpp"

namespace rheo::forcelog {

struct ReadOptions {
  // Drop data rows that break the spec (field count, number, time, phase) instead of failing;
  // ForceLog::skipped_rows counts them and skipped_reasons keeps the first max_skip_messages.
  // Metadata and header errors are never skipped.
  bool skip_bad_rows = false;
  std::size_t max_skip_messages = 20;
  // Look the rig id up in the profile search path (profile::find_profile).
  bool check_rig = true;
};

ForceLog read_forcelog(const std::filesystem::path& file, const ReadOptions& options = {});
// `source_name` is what messages call the input (a file name, "<stdin>").
ForceLog read_forcelog(std::istream& in, const std::string& source_name, const ReadOptions& options = {});

// Consecutive rows of a log as the streaming reader hands them out: the columns of ForceLog for
// rows [first_row, first_row + rows) of the log. Valid only during the RowSink::rows call.
struct RowBlock {
  std::size_t first_row = 0;
  std::size_t rows = 0;
  std::span<const double> t_s, Fn_N, Ft_N, delta_mm, n_rpm;
  std::span<const Phase> phase;
  std::span<const double> setpoint_rpm;  // empty when the log has no such column
  std::span<const std::int32_t> rep;     // empty when the log has no such column
  std::span<const TextColumn> extra;     // in the order of ForceLog::extra, `rows` fields each
                                         // (none when the sink does not keep text)
};

// Where the streaming reader puts what it reads.
class RowSink {
 public:
  virtual ~RowSink() = default;
  // Once, at the header line: the metadata and the columns (no rows yet).
  virtual void begin(const ForceLog& header) = 0;
  // After the first row, when the input's size is known: about how many rows are still to come
  // and how many bytes of input they are in (for a sink that reserves memory).
  virtual void expect_rows(std::size_t rows, std::uint64_t bytes) {
    (void)rows;
    (void)bytes;
  }
  // The rows, in file order, a few thousand at a time.
  virtual void rows(const RowBlock& block) = 0;
  // False for a sink that reads no text column (RowBlock::extra then has no fields; the numeric
  // ones among them are still checked to be numbers).
  virtual bool keeps_text() const { return true; }
};

// Reads the input as read_forcelog does — the same checks, values and errors — but hands its rows
// to `sink` a block at a time instead of keeping them all: for a caller that needs one pass over
// the rows (the reduction), the log is never in memory as a whole. Returns the log without rows
// (metadata, columns, the skip report). An error is thrown when the bad row is reached, after the
// rows before it were handed out.
ForceLog read_forcelog_rows(const std::filesystem::path& file, RowSink& sink, const ReadOptions& options = {});
ForceLog read_forcelog_rows(std::istream& in, const std::string& source_name, RowSink& sink,
                            const ReadOptions& options = {});

}  // namespace rheo::forcelog
