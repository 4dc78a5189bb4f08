#pragma once
// The pixels the producer writes into every frame, and the peer's check of them: a grey level
// from the sequence number, so that a frame overwritten or stale on arrival is detected.
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace vigor::bench {

inline uint8_t grey_of(uint64_t seq) { return static_cast<uint8_t>(seq * 37 + 11); }

inline void fill_pixels(uint8_t* data, size_t bytes, uint64_t seq) {
  std::memset(data, grey_of(seq), bytes);
}

// First, middle and last pixel: enough to see a torn or stale frame without reading all of it.
inline bool pixels_match(const uint8_t* data, size_t bytes, uint64_t seq) {
  if (bytes == 0) return false;
  const uint8_t g = grey_of(seq);
  return data[0] == g && data[bytes / 2] == g && data[bytes - 1] == g;
}

}  // namespace vigor::bench
