#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace vigor::bench {

struct LatencyStats {
  size_t count = 0;
  double p50_us = NAN;
  double p99_us = NAN;
  double max_us = NAN;
};

// Nearest-rank percentiles of durations given in nanoseconds.
inline LatencyStats latency_stats(std::vector<int64_t> durations_ns) {
  LatencyStats s;
  s.count = durations_ns.size();
  if (durations_ns.empty()) return s;
  std::sort(durations_ns.begin(), durations_ns.end());
  const auto rank = [&](double p) {
    const auto r = static_cast<size_t>(std::ceil(p * static_cast<double>(durations_ns.size())));
    return static_cast<double>(durations_ns[std::clamp<size_t>(r, 1, durations_ns.size()) - 1]) /
           1e3;
  };
  s.p50_us = rank(0.50);
  s.p99_us = rank(0.99);
  s.max_us = static_cast<double>(durations_ns.back()) / 1e3;
  return s;
}

}  // namespace vigor::bench
