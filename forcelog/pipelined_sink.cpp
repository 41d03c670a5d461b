#include "forcelog/pipelined_sink.hpp"

#include <utility>

namespace rheo::forcelog {

PipelinedSink::PipelinedSink(RowSink& inner, std::size_t depth) : inner_(inner), depth_(depth < 1 ? 1 : depth) {}

PipelinedSink::~PipelinedSink() { stop_and_join(true); }

void PipelinedSink::begin(const ForceLog& header) {
  inner_.begin(header);  // on the reader's thread: what it throws (an unknown rig) is thrown here
  worker_ = std::thread([this] { work(); });
}

void PipelinedSink::expect_rows(std::size_t rows, std::uint64_t bytes) {
  Owned item = spare();
  item.expect = true;
  item.rows = rows;
  item.bytes = bytes;
  push(std::move(item));
}

void PipelinedSink::rows(const RowBlock& block) {
  Owned item = spare();
  item.expect = false;
  item.first_row = block.first_row;
  item.rows = block.rows;
  const auto copy = [](auto& to, const auto& from) { to.assign(from.begin(), from.end()); };
  copy(item.t_s, block.t_s);
  copy(item.Fn_N, block.Fn_N);
  copy(item.Ft_N, block.Ft_N);
  copy(item.delta_mm, block.delta_mm);
  copy(item.n_rpm, block.n_rpm);
  copy(item.setpoint_rpm, block.setpoint_rpm);
  copy(item.phase, block.phase);
  copy(item.rep, block.rep);
  copy(item.extra, block.extra);
  push(std::move(item));
}

RowBlock PipelinedSink::Owned::view() const {
  RowBlock block;
  block.first_row = first_row;
  block.rows = rows;
  block.t_s = t_s;
  block.Fn_N = Fn_N;
  block.Ft_N = Ft_N;
  block.delta_mm = delta_mm;
  block.n_rpm = n_rpm;
  block.setpoint_rpm = setpoint_rpm;
  block.phase = phase;
  block.rep = rep;
  block.extra = extra;
  return block;
}

PipelinedSink::Owned PipelinedSink::spare() {
  std::lock_guard lock(mutex_);
  if (failure_) std::rethrow_exception(failure_);
  if (spares_.empty()) return {};
  Owned item = std::move(spares_.back());
  spares_.pop_back();
  return item;
}

void PipelinedSink::push(Owned item) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < depth_ || failure_; });
  if (failure_) std::rethrow_exception(failure_);
  queue_.push_back(std::move(item));
  changed_.notify_all();
}

void PipelinedSink::work() {
  for (;;) {
    Owned item;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return !queue_.empty() || closing_; });
      if (queue_.empty() || drop_) return;
      item = std::move(queue_.front());
      queue_.pop_front();
    }
    try {
      if (item.expect) {
        inner_.expect_rows(item.rows, item.bytes);
      } else {
        inner_.rows(item.view());
      }
    } catch (...) {
      std::lock_guard lock(mutex_);
      failure_ = std::current_exception();
      queue_.clear();  // nothing after a failure is taken, as on one thread
      changed_.notify_all();
      return;
    }
    std::lock_guard lock(mutex_);
    spares_.push_back(std::move(item));
    changed_.notify_all();
  }
}

void PipelinedSink::stop_and_join(bool drop_queued) {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
    drop_ = drop_ || drop_queued;
    changed_.notify_all();
  }
  if (worker_.joinable()) worker_.join();
}

void PipelinedSink::finish() {
  stop_and_join(false);
  if (failure_) std::rethrow_exception(failure_);
}

void PipelinedSink::finish_after(std::exception_ptr error) {
  stop_and_join(false);
  std::rethrow_exception(failure_ ? failure_ : error);
}

}  // namespace rheo::forcelog
