#include "file_sink.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <system_error>
#include <vector>

namespace vigor::mcap {
namespace {

[[noreturn]] void throw_errno(const char* what) {
  throw std::system_error(errno, std::generic_category(), what);
}

}  // namespace

FileSink::FileSink(const std::filesystem::path& path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw_errno("open");
}

FileSink::~FileSink() {
  if (fd_ >= 0) ::close(fd_);
}

void FileSink::write_all(std::span<const iovec> buffers) {
  std::vector<iovec> pending(buffers.begin(), buffers.end());
  std::size_t first = 0;
  while (first < pending.size()) {
    if (pending[first].iov_len == 0) {
      ++first;
      continue;
    }
    const int count = static_cast<int>(std::min<std::size_t>(pending.size() - first, IOV_MAX));
    const ssize_t n = ::writev(fd_, pending.data() + first, count);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw_errno("write");
    }
    offset_ += static_cast<std::uint64_t>(n);
    std::size_t left = static_cast<std::size_t>(n);
    while (left > 0 && first < pending.size()) {
      iovec& v = pending[first];
      const std::size_t used = std::min(left, v.iov_len);
      v.iov_base = static_cast<char*>(v.iov_base) + used;
      v.iov_len -= used;
      left -= used;
      if (v.iov_len == 0) ++first;
    }
  }
}

void FileSink::sync() {
  if (::fdatasync(fd_) != 0) throw_errno("fdatasync");
}

void FileSink::truncate(std::uint64_t size) {
  if (::ftruncate(fd_, static_cast<off_t>(size)) != 0) throw_errno("ftruncate");
  if (::lseek(fd_, static_cast<off_t>(size), SEEK_SET) < 0) throw_errno("lseek");
  offset_ = size;
}

void FileSink::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw_errno("close");
}

}  // namespace vigor::mcap
