#pragma once
// A recorded force log in memory: the content of one rheo-forcelog/1 file
// (docs/reference/forcelog-csv-v1.md), calibrated channels in physical units.
#include <algorithm>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rheo::forcelog {

enum class Phase : std::uint8_t { work, tare, idle };

// The fields of one text column: all their bytes in one buffer and where each field ends, so that
// a ten-million-row column is two allocations rather than ten million strings (which were a
// quarter of the reader's time and 32 bytes a field). Reads like a vector of string_view.
class TextColumn {
 public:
  class const_iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = std::string_view;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = std::string_view;
    const_iterator() = default;
    const_iterator(const TextColumn* column, std::size_t i) : column_(column), i_(i) {}
    std::string_view operator*() const { return (*column_)[i_]; }
    std::string_view operator[](difference_type n) const { return (*column_)[i_ + static_cast<std::size_t>(n)]; }
    const_iterator& operator++() { return ++i_, *this; }
    const_iterator operator++(int) { return {column_, i_++}; }
    const_iterator& operator--() { return --i_, *this; }
    const_iterator operator--(int) { return {column_, i_--}; }
    const_iterator& operator+=(difference_type n) { return i_ += static_cast<std::size_t>(n), *this; }
    const_iterator& operator-=(difference_type n) { return i_ -= static_cast<std::size_t>(n), *this; }
    friend const_iterator operator+(const_iterator it, difference_type n) { return it += n; }
    friend const_iterator operator+(difference_type n, const_iterator it) { return it += n; }
    friend const_iterator operator-(const_iterator it, difference_type n) { return it -= n; }
    friend difference_type operator-(const_iterator a, const_iterator b) {
      return static_cast<difference_type>(a.i_) - static_cast<difference_type>(b.i_);
    }
    friend bool operator==(const_iterator a, const_iterator b) { return a.i_ == b.i_; }
    friend auto operator<=>(const_iterator a, const_iterator b) { return a.i_ <=> b.i_; }

   private:
    const TextColumn* column_ = nullptr;
    std::size_t i_ = 0;
  };

  // What `column[i]` gives on a column that may be changed: reads as the field's text; assigning
  // replaces the field (which moves every later field: for fixing up a log, not for filling one).
  class FieldRef {
   public:
    FieldRef(TextColumn& column, std::size_t i) : column_(column), i_(i) {}
    FieldRef& operator=(std::string_view text) {
      column_.assign(i_, text);
      return *this;
    }
    operator std::string_view() const { return std::as_const(column_)[i_]; }
    std::string str() const { return std::string(std::string_view(*this)); }
    friend bool operator==(const FieldRef& a, std::string_view b) { return std::string_view(a) == b; }

   private:
    TextColumn& column_;
    std::size_t i_;
  };

  TextColumn() = default;
  TextColumn(const std::vector<std::string>& fields) {  // NOLINT(google-explicit-constructor): reads as one
    std::size_t bytes = 0;
    for (const auto& f : fields) {
      bytes += f.size();
    }
    reserve(fields.size(), bytes);
    for (const auto& f : fields) {
      push_back(f);
    }
  }
  TextColumn(std::initializer_list<std::string_view> fields) {
    for (auto f : fields) {
      push_back(f);
    }
  }

  std::size_t size() const { return ends_.size(); }
  bool empty() const { return ends_.empty(); }
  std::string_view operator[](std::size_t i) const {
    const std::size_t begin = i == 0 ? 0 : ends_[i - 1];
    return std::string_view(bytes_).substr(begin, ends_[i] - begin);
  }
  FieldRef operator[](std::size_t i) { return {*this, i}; }
  std::string_view at(std::size_t i) const {
    if (i >= size()) {
      throw std::out_of_range("TextColumn::at");
    }
    return (*this)[i];
  }
  std::string_view back() const { return (*this)[size() - 1]; }
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size()}; }

  void reserve(std::size_t fields, std::size_t bytes = 0) {
    ends_.reserve(fields);
    bytes_.reserve(bytes);
  }
  void push_back(std::string_view text) {
    bytes_.append(text);
    ends_.push_back(bytes_.size());
  }
  void emplace_back(std::string_view text) { push_back(text); }
  // Appends every field of `other`.
  void append(const TextColumn& other) {
    const std::uint64_t offset = bytes_.size();
    bytes_.append(other.bytes_);
    for (const std::uint64_t end : other.ends_) {
      ends_.push_back(offset + end);
    }
  }
  void pop_back() {
    ends_.pop_back();
    bytes_.resize(ends_.empty() ? 0 : ends_.back());
  }
  void clear() {
    ends_.clear();
    bytes_.clear();
  }
  // Replaces field i (moves the bytes of every later field).
  void assign(std::size_t i, std::string_view text) {
    const std::size_t begin = i == 0 ? 0 : ends_[i - 1];
    const std::size_t old_size = ends_[i] - begin;
    bytes_.replace(begin, old_size, text);
    for (std::size_t j = i; j < ends_.size(); ++j) {
      ends_[j] = ends_[j] - old_size + text.size();
    }
  }
  std::vector<std::string> to_strings() const { return {begin(), end()}; }

  // The fields' bytes back to back, and where each field ends in them (for bulk use).
  std::string_view bytes() const { return bytes_; }
  const std::vector<std::uint64_t>& ends() const { return ends_; }
  // For the reader, which fills the buffers directly.
  std::string& bytes_buffer() { return bytes_; }
  std::vector<std::uint64_t>& ends_buffer() { return ends_; }

  friend bool operator==(const TextColumn& a, const TextColumn& b) {
    return a.ends_ == b.ends_ && a.bytes_ == b.bytes_;
  }
  friend bool operator==(const TextColumn& a, const std::vector<std::string>& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
  }

 private:
  std::string bytes_;
  std::vector<std::uint64_t> ends_;  // ends_[i]: one past the last byte of field i
};

struct ForceLog {
  std::string source;  // file the log came from (for messages)

  // Metadata block in file order, every key kept (unknown ones too).
  std::vector<std::pair<std::string, std::string>> metadata;
  std::string rig;                     // required key `rig`: a profile id
  double sample_rate_hz = 0;           // required key `sample_rate_hz`
  std::string material;                // optional `material` ("" if absent)
  std::optional<double> moisture_pct;  // optional `moisture_pct`
  bool speed_is_measured = false;      // `speed_source: measured`

  // Header in file order (required, optional and extra columns).
  std::vector<std::string> columns;

  // Required columns, one entry per row.
  std::vector<double> t_s;
  std::vector<double> Fn_N;
  std::vector<double> Ft_N;
  std::vector<double> delta_mm;
  std::vector<double> n_rpm;
  std::vector<Phase> phase;
  // Optional columns of the spec; empty when the file has no such column.
  std::vector<double> setpoint_rpm;
  std::vector<std::int32_t> rep;
  // Every other column (spec-optional numeric ones such as drive_freq_hz, and unknown extras),
  // kept as the text of each field so that nothing is changed on the way through.
  std::vector<std::pair<std::string, TextColumn>> extra;

  // Rows dropped on request (ReadOptions::skip_bad_rows): how many, and why (the first few,
  // each a full "FILE:LINE: 'column': problem" message). Zero unless skipping was asked for.
  std::size_t skipped_rows = 0;
  std::vector<std::string> skipped_reasons;

  std::size_t rows() const { return t_s.size(); }
  const std::string* find_metadata(const std::string& key) const {
    for (const auto& [k, v] : metadata) {
      if (k == key) {
        return &v;
      }
    }
    return nullptr;
  }
};

}  // namespace rheo::forcelog
