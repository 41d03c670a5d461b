#pragma once
// Hands out the lines of an input without a copy per line: either of an input read in large
// chunks (256 KiB by default), or of one block of memory that holds the whole input (a mapped
// file), which is never copied at all.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string_view>

namespace rheo::forcelog::detail {

class LineReader {
 public:
  // fill(buffer, size) puts up to size bytes into buffer and returns how many; 0 = end of input.
  using Fill = std::function<std::size_t(char*, std::size_t)>;
  explicit LineReader(Fill fill, std::size_t chunk_bytes = std::size_t{1} << 18)
      : fill_(std::move(fill)),
        buffer_(std::make_unique_for_overwrite<char[]>(chunk_bytes)),
        data_(buffer_.get()),
        capacity_(chunk_bytes) {}
  // The lines of `whole`, which must stay valid while the reader is used.
  explicit LineReader(std::string_view whole) : data_(whole.data()), end_(whole.size()), eof_(true) {}

  // The next line without its '\n' (nor a '\r' before it); false at the end of the input. The view
  // is valid until the next call.
  bool next(std::string_view& line) {
    for (;;) {
      const char* begin = data_ + pos_;
      const auto* newline = pos_ < end_ ? static_cast<const char*>(std::memchr(begin, '\n', end_ - pos_)) : nullptr;
      if (newline != nullptr) {
        const auto length = static_cast<std::size_t>(newline - begin);
        pos_ += length + 1;
        consumed_ += length + 1;
        line = without_cr(begin, length);
        ++number_;
        return true;
      }
      if (eof_) {
        if (pos_ == end_) {
          return false;
        }
        const std::size_t length = end_ - pos_;
        pos_ = end_;
        consumed_ += length;
        line = without_cr(begin, length);
        ++number_;
        return true;
      }
      const std::size_t rest = end_ - pos_;
      if (pos_ > 0) {
        std::memmove(buffer_.get(), begin, rest);
        pos_ = 0;
        end_ = rest;
      }
      if (end_ == capacity_) {  // a line longer than a chunk
        auto bigger = std::make_unique_for_overwrite<char[]>(capacity_ * 2);
        std::memcpy(bigger.get(), buffer_.get(), end_);
        buffer_ = std::move(bigger);
        data_ = buffer_.get();
        capacity_ *= 2;
      }
      const std::size_t got = fill_(buffer_.get() + end_, capacity_ - end_);
      if (got == 0) {
        eof_ = true;
      }
      end_ += got;
    }
  }

  // What is in the buffer from the start of the next line on (possibly part of a line only, or
  // nothing, when the buffer needs a refill: next() does that). For a caller that finds the end of
  // the next line itself and then steps over it with skip_line().
  std::string_view buffered() const { return {data_ + pos_, end_ - pos_}; }
  // Steps over the next line, `bytes` long with its '\n', as if next() had returned it.
  void skip_line(std::size_t bytes) {
    pos_ += bytes;
    consumed_ += bytes;
    ++number_;
  }

  // 1-based number of the line last returned (0 before the first).
  std::size_t line_number() const { return number_; }
  // Bytes of input handed out so far, line ends included.
  std::uint64_t bytes_consumed() const { return consumed_; }

 private:
  static std::string_view without_cr(const char* begin, std::size_t length) {
    if (length > 0 && begin[length - 1] == '\r') {
      --length;
    }
    return {begin, length};
  }

  Fill fill_;
  std::unique_ptr<char[]> buffer_;  // not zero-filled: every byte read is written by fill_ first
  const char* data_ = nullptr;      // buffer_, or the caller's whole input
  std::size_t capacity_ = 0;
  std::size_t pos_ = 0;
  std::size_t end_ = 0;
  std::size_t number_ = 0;
  std::uint64_t consumed_ = 0;
  bool eof_ = false;
};

}  // namespace rheo::forcelog::detail
