#pragma once
// Memory for the reader: a read-only mapping of a whole file, and the advice to back a large
// buffer that is about to be filled with huge pages.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>

#include <sys/mman.h>
#include <sys/stat.h>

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
    (void)::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
#else
  (void)data;
  (void)bytes;
#endif
}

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
    void* data = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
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
