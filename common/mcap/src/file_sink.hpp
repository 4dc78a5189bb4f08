#pragma once
// An append-only file written with POSIX calls so that every failure has its errno (internal).

#include <sys/uio.h>

#include <cstdint>
#include <filesystem>
#include <span>

namespace vigor::mcap {

// Throws std::system_error (code = errno) on any failure.
class FileSink {
 public:
  explicit FileSink(const std::filesystem::path& path);  // creates or truncates
  ~FileSink();
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;

  // Writes all buffers in order (retrying short writes and EINTR).
  void write_all(std::span<const iovec> buffers);
  void sync();
  // Cuts the file back to `size` bytes and continues writing from there.
  void truncate(std::uint64_t size);
  void close();
  std::uint64_t offset() const { return offset_; }

 private:
  int fd_ = -1;
  std::uint64_t offset_ = 0;
};

}  // namespace vigor::mcap
