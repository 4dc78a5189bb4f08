#pragma once
// Fixed-rate ticks for the benchmarks' senders. After an overrun it restarts from now instead of
// bursting to catch up: a burst would measure the queue, not the path.
#include <chrono>
#include <cstdint>
#include <thread>

namespace vigor::test {

class Pacer {
 public:
  using Clock = std::chrono::steady_clock;

  explicit Pacer(double rate_hz)
      : period_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(1.0 / rate_hz))),
        next_(Clock::now()) {}

  void wait() {
    next_ += period_;
    const auto now = Clock::now();
    if (next_ < now) {
      next_ = now;
      ++overruns_;
    } else {
      std::this_thread::sleep_until(next_);
    }
  }
  // Ticks that came too late to wait for.
  uint64_t overruns() const { return overruns_; }

 private:
  Clock::duration period_;
  Clock::time_point next_;
  uint64_t overruns_ = 0;
};

}  // namespace vigor::test
