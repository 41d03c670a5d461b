#include "reduction/stream.hpp"

#include <algorithm>
#include <optional>
#include <vector>

#include "forcelog/pipelined_sink.hpp"
#include "reduction/segments.hpp"

namespace rheo::reduction {
namespace {

// Takes the rows as they come, finds the segments (SegmentSplitter) and analyses each work and
// tare segment as soon as it ends, from a copy of its rows only.
class StreamReducer final : public forcelog::RowSink {
 public:
  explicit StreamReducer(const RigOfLog& rig_of) : rig_of_(rig_of) {}

  void begin(const forcelog::ForceLog& header) override {
    rig_ = rig_of_(header);
    out_.source = header.source;
    out_.rig = rig_->id;
    out_.material = header.material;
    out_.moisture_pct = header.moisture_pct;
    const auto has = [&](const char* name) {
      return std::find(header.columns.begin(), header.columns.end(), name) != header.columns.end();
    };
    has_rep_ = has("rep");
    splitter_.emplace(rig_->speed.resolution_rpm, has("setpoint_rpm"), has_rep_, header.speed_is_measured);
  }

  void rows(const forcelog::RowBlock& block) override {
    const bool has_setpoint = !block.setpoint_rpm.empty();
    std::size_t from = 0;  // the block's rows [from, i) belong to the splitter's current segment
    for (std::size_t i = 0; i < block.rows; ++i) {
      Segment done;
      if (splitter_->add(block.first_row + i, block.phase[i], block.n_rpm[i],
                         has_setpoint ? block.setpoint_rpm[i] : 0.0, has_rep_ ? block.rep[i] : 0, done)) {
        keep(block, from, i, done.phase);
        segment_ended(done);
        from = i;
      }
    }
    if (block.rows > 0) keep(block, from, block.rows, splitter_->current().phase);
    rows_ = block.first_row + block.rows;
  }

  // The reduction reads no text column.
  bool keeps_text() const override { return false; }

  // After the last row: the reduction, as reduce_log makes it.
  LogReduction finish(const ReduceOptions& options) {
    Segment done;
    if (splitter_ && splitter_->finish(rows_, done)) segment_ended(done);
    assign_legs(segments_, rig_ ? rig_->speed.resolution_rpm : 1.0, has_rep_);
    // The analyses were made before the legs and repetitions were known; they did not use them.
    std::size_t k = 0;
    for (const auto& seg : segments_)
      if (seg.phase != forcelog::Phase::idle) out_.segments[k++].segment = seg;
    if (rig_) reduce_segments(out_, *rig_, options);
    return std::move(out_);
  }

 private:
  // Rows [from, to) of the block, of the segment at hand: kept unless it is idle (never analysed).
  void keep(const forcelog::RowBlock& block, std::size_t from, std::size_t to, forcelog::Phase phase) {
    if (phase == forcelog::Phase::idle || from == to) return;
    const auto append = [&](std::vector<double>& kept, std::span<const double> column) {
      kept.insert(kept.end(), column.begin() + static_cast<std::ptrdiff_t>(from),
                  column.begin() + static_cast<std::ptrdiff_t>(to));
    };
    append(t_s_, block.t_s);
    append(Fn_N_, block.Fn_N);
    append(Ft_N_, block.Ft_N);
    append(delta_mm_, block.delta_mm);
    append(n_rpm_, block.n_rpm);
  }

  void segment_ended(const Segment& seg) {
    segments_.push_back(seg);
    if (seg.phase != forcelog::Phase::idle)
      out_.segments.push_back(analyse_segment({t_s_, Fn_N_, Ft_N_, delta_mm_, n_rpm_}, seg, rig_->steady_state));
    for (auto* column : {&t_s_, &Fn_N_, &Ft_N_, &delta_mm_, &n_rpm_}) column->clear();
  }

  const RigOfLog& rig_of_;
  std::optional<profile::RigProfile> rig_;
  std::optional<SegmentSplitter> splitter_;
  bool has_rep_ = false;
  std::size_t rows_ = 0;
  std::vector<Segment> segments_;                             // every segment, idle ones too
  std::vector<double> t_s_, Fn_N_, Ft_N_, delta_mm_, n_rpm_;  // the rows of the segment at hand
  LogReduction out_;
};

}  // namespace

StreamedReduction reduce_forcelog_file(const std::filesystem::path& file, const RigOfLog& rig_of,
                                       const ReduceOptions& options, const forcelog::ReadOptions& read_options) {
  // The reduction takes each block on a thread of its own while the reader parses the next: on
  // two cores the pass costs about the reading alone (bench/run_reduction_bench.sh, "stream").
  StreamReducer reducer(rig_of);
  forcelog::PipelinedSink pipeline(reducer);
  StreamedReduction result;
  try {
    result.header = forcelog::read_forcelog_rows(file, pipeline, read_options);
  } catch (...) {
    pipeline.finish_after(std::current_exception());
  }
  pipeline.finish();
  result.reduction = reducer.finish(options);
  return result;
}

}  // namespace rheo::reduction
