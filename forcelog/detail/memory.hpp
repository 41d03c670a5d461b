#pragma once
// Memory for the reader: a read-only mapping of a whole file, and the advice to back a large
// buffer that is about to be filled with huge pages.
#include <sys/mman.h>
#include <sys/stat.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

namespace rheo::forcelog::detail {

// Asks the kernel to back [data, data + bytes) with transparent huge pages where the system
// allows it on request (`madvise` in /sys/kernel/mm/transparent_hugepage/enabled). Only whole
// 2 MiB pages inside the range are advised; nothing changes when the advice is refused.
inline void advise_huge_pages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + huge - 1) & ~(huge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(huge - 1);
  if (data != nullptr && end > begin) {
    // NOLINTNEXTLINE(performance-no-int-to-ptr): madvise wants the page boundary computed above.
    (void)::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
#else
  (void)data;
  (void)bytes;
#endif
}

// Faults in, on a second thread, the pages of buffers that the caller is about to fill front to
// back, a slice of every buffer at a time so that it keeps ahead of a caller that fills them all
// at the same pace. A page the kernel has to find and zero for the first write costs the reader
// as much as parsing the row; this moves that cost to the other core. MADV_POPULATE_WRITE only
// maps pages (zero-filled where new) and never changes what a mapped page holds, so it cannot
// race with the caller's writes; where it is unknown (Linux < 5.14) the first call fails and the
// thread stops.
class Prefaulter {
 public:
  Prefaulter() = default;
  Prefaulter(const Prefaulter&) = delete;
  Prefaulter& operator=(const Prefaulter&) = delete;
  ~Prefaulter() { stop(); }

  void add(void* data, std::size_t bytes) {
    if (data != nullptr && bytes > 0) {
      ranges_.push_back({static_cast<char*>(data), bytes});
    }
  }
  void start() {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
    if (ranges_.empty() || thread_.joinable()) {
      return;
    }
    thread_ = std::thread([this] { run(); });
#endif
  }
  // Stops and waits for the thread (at the latest before the buffers are freed).
  void stop() {
    stop_.store(true, std::memory_order_relaxed);
    if (thread_.joinable()) {
      thread_.join();
    }
  }

 private:
  struct Range {
    char* data;
    std::size_t bytes;
  };
  void run() {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
    constexpr std::size_t steps = 512;
    constexpr std::uintptr_t page = 4096;
    for (std::size_t step = 0; step < steps; ++step) {
      for (const auto& r : ranges_) {
        if (stop_.load(std::memory_order_relaxed)) {
          return;
        }
        // Whole pages inside the range only: the allocation's first and last page may be shared.
        const auto base = reinterpret_cast<std::uintptr_t>(r.data);
        const auto lo = (base + r.bytes * step / steps + page - 1) & ~(page - 1);
        const auto hi = (base + r.bytes * (step + 1) / steps) & ~(page - 1);
        // NOLINTNEXTLINE(performance-no-int-to-ptr): madvise wants the page boundary computed above.
        if (hi > lo && ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_POPULATE_WRITE) != 0) {
          return;
        }
      }
    }
#endif
  }
  std::vector<Range> ranges_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// A regular file mapped read-only, unmapped when destroyed. map() gives nothing for what cannot
// be mapped (not a regular file, an empty file, a failed mmap), and the caller reads it another way.
// The file must not be truncated while it is mapped (the process would get SIGBUS).
class MappedFile {
 public:
  static std::optional<MappedFile> map(int fd) {
    struct stat st {};
    if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size <= 0) {
      return std::nullopt;
    }
    const auto size = static_cast<std::size_t>(st.st_size);
    void* data = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (data == MAP_FAILED) {
      return std::nullopt;
    }
    (void)::madvise(data, size, MADV_SEQUENTIAL);
    (void)::madvise(data, size, MADV_WILLNEED);
    return MappedFile(static_cast<const char*>(data), size);
  }
  MappedFile(MappedFile&& other) noexcept
      : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}
  MappedFile& operator=(MappedFile&&) = delete;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile() {
    if (data_ != nullptr) {
      ::munmap(const_cast<char*>(data_), size_);
    }
  }
  std::string_view text() const { return {data_, size_}; }

 private:
  MappedFile(const char* data, std::size_t size) : data_(data), size_(size) {}
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace rheo::forcelog::detail
