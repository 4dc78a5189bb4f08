#pragma once
// A read-only memory map of a whole file (internal).

#include <cstdint>
#include <filesystem>
#include <vigor/mcap/records.hpp>

namespace vigor::mcap {

class MappedFile {
 public:
  // Throws McapError naming the file if it cannot be opened or mapped.
  explicit MappedFile(const std::filesystem::path& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  ByteView bytes() const { return {data_, size_}; }
  std::uint64_t size() const { return size_; }

 private:
  const std::uint8_t* data_ = nullptr;
  std::uint64_t size_ = 0;
};

}  // namespace vigor::mcap
