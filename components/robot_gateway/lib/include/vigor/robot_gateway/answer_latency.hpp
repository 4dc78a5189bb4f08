#pragma once
// How long the gateway takes to answer the controller's cycles: from the cycle's start on the
// controller's clock (State.cycle_time_ns) to the Command leaving. Both are CLOCK_MONOTONIC, so
// the figure exists only when gateway and controller share a host (the simulated cell); across
// hosts the difference is meaningless and is not recorded. The real-time link thread records
// (lock-free, no allocation); the heartbeat reads.
#include <array>
#include <atomic>
#include <cstdint>

namespace vigor::robot_gateway {

class AnswerLatency {
 public:
  static constexpr int64_t kBinNs = 10'000;  // 10 µs bins
  static constexpr size_t kBins = 5000;      // to 50 ms; anything later goes in the last bin

  // Ignores what cannot be one host's latency (negative, or a second or more).
  void record(int64_t latency_ns) noexcept;

  struct Summary {
    uint64_t count = 0;
    double p50_ms = 0, p99_ms = 0, max_ms = 0;  // percentiles to one bin (10 µs)
  };
  Summary summary() const;

 private:
  std::array<std::atomic<uint32_t>, kBins> bins_{};
  std::atomic<uint64_t> count_{0};
  std::atomic<int64_t> max_ns_{0};
};

}  // namespace vigor::robot_gateway
