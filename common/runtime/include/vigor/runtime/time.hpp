#pragma once
#include <chrono>
#include <cstdint>

namespace vigor::runtime {

// Wall-clock time, ns since the Unix epoch: what message stamps carry (comparable across hosts
// only as far as their clocks are synchronised, e.g. by PTP or chrony).
inline int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Monotonic time, ns: for deadlines, rates and latencies inside one host.
inline int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace vigor::runtime
