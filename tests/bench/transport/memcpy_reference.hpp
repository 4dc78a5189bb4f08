#pragma once
// The reference of the goal: one memcpy of a frame, source and destination not in cache.
#include <cstddef>

#include "stats.hpp"

namespace vigor::bench {

// Copies `bytes` `iterations` times, rotating source and destination through an arena several
// times the last-level cache, so that every copy reads and writes memory that is not cached
// (as a frame fresh from the camera's DMA going into a new buffer).
LatencyStats memcpy_reference(size_t bytes, int iterations);

// Size of the last-level cache, bytes (from sysfs; 32 MiB if unknown).
size_t last_level_cache_bytes();

}  // namespace vigor::bench
