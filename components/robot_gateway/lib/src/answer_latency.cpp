#include "vigor/robot_gateway/answer_latency.hpp"

#include <algorithm>

namespace vigor::robot_gateway {

void AnswerLatency::record(int64_t latency_ns) noexcept {
  if (latency_ns < 0 || latency_ns >= 1'000'000'000) return;
  const auto bin = std::min(static_cast<size_t>(latency_ns / kBinNs), kBins - 1);
  bins_[bin].fetch_add(1, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  int64_t seen = max_ns_.load(std::memory_order_relaxed);
  while (latency_ns > seen &&
         !max_ns_.compare_exchange_weak(seen, latency_ns, std::memory_order_relaxed)) {
  }
}

AnswerLatency::Summary AnswerLatency::summary() const {
  std::array<uint32_t, kBins> bins{};
  uint64_t total = 0;
  for (size_t i = 0; i < kBins; ++i) total += bins[i] = bins_[i].load(std::memory_order_relaxed);
  Summary s;
  s.count = total;
  s.max_ms = static_cast<double>(max_ns_.load(std::memory_order_relaxed)) * 1e-6;
  if (total == 0) return s;
  // The upper edge of the bin that holds the fraction q of the answers.
  auto percentile = [&](double q) {
    const auto rank = static_cast<uint64_t>(q * static_cast<double>(total - 1)) + 1;
    uint64_t seen = 0;
    for (size_t i = 0; i < kBins; ++i) {
      seen += bins[i];
      if (seen >= rank) return std::min(static_cast<double>((i + 1) * kBinNs) * 1e-6, s.max_ms);
    }
    return s.max_ms;
  };
  s.p50_ms = percentile(0.50);
  s.p99_ms = percentile(0.99);
  return s;
}

}  // namespace vigor::robot_gateway
