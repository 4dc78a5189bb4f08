#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), the checksum MCAP uses everywhere.

#include <cstdint>
#include <span>

namespace vigor::mcap {

class Crc32 {
 public:
  void update(std::span<const std::uint8_t> bytes);
  std::uint32_t value() const { return ~state_; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

std::uint32_t crc32(std::span<const std::uint8_t> bytes);

}  // namespace vigor::mcap
