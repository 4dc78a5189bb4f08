#include "memcpy_reference.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "vigor/runtime/time.hpp"

namespace vigor::bench {

size_t last_level_cache_bytes() {
  size_t largest = 0;
  for (int index = 0; index < 8; ++index) {
    std::ifstream in("/sys/devices/system/cpu/cpu0/cache/index" + std::to_string(index) + "/size");
    std::string text;
    if (!(in >> text) || text.empty()) continue;
    size_t value = std::strtoull(text.c_str(), nullptr, 10);
    if (text.back() == 'K') value <<= 10;
    if (text.back() == 'M') value <<= 20;
    largest = std::max(largest, value);
  }
  return largest > 0 ? largest : size_t{32} << 20;
}

LatencyStats memcpy_reference(size_t bytes, int iterations) {
  constexpr size_t kPage = 4096;
  const size_t slot = (bytes + kPage - 1) / kPage * kPage;
  // Two slots per copy; 8x the cache between two uses of the same slot evicts it for sure.
  const size_t arena_bytes = std::max(8 * last_level_cache_bytes(), 4 * slot);
  const size_t slots = arena_bytes / slot;
  std::unique_ptr<uint8_t[]> arena(new uint8_t[slots * slot]);
  // Touch every page first so page faults are not measured.
  std::memset(arena.get(), 0x5a, slots * slot);

  std::vector<int64_t> durations;
  durations.reserve(static_cast<size_t>(iterations));
  for (int i = 0; i < iterations; ++i) {
    uint8_t* src = arena.get() + (2 * static_cast<size_t>(i)) % slots * slot;
    uint8_t* dst = arena.get() + (2 * static_cast<size_t>(i) + 1) % slots * slot;
    const int64_t t0 = runtime::monotonic_ns();
    std::memcpy(dst, src, bytes);
    const int64_t t1 = runtime::monotonic_ns();
    durations.push_back(t1 - t0);
    // Keep the copy observable so it cannot be elided.
    asm volatile("" : : "r"(dst) : "memory");
  }
  return latency_stats(std::move(durations));
}

}  // namespace vigor::bench
