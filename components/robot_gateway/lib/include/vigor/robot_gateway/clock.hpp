#pragma once
// The gateway's time source, injectable so that unit tests run deterministically.

#include <atomic>
#include <chrono>

namespace vigor::robot_gateway {

using Nanoseconds = std::chrono::nanoseconds;

class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic time (any epoch).
  virtual Nanoseconds now() const = 0;
};

class SteadyClock final : public Clock {
 public:
  Nanoseconds now() const override {
    return std::chrono::duration_cast<Nanoseconds>(
        std::chrono::steady_clock::now().time_since_epoch());
  }
};

// Time moves only when a test says so.
class FakeClock final : public Clock {
 public:
  Nanoseconds now() const override { return Nanoseconds(now_ns_.load()); }
  void advance(Nanoseconds d) { now_ns_ += d.count(); }
  void set(Nanoseconds t) { now_ns_ = t.count(); }

 private:
  std::atomic<int64_t> now_ns_{1'000'000'000};
};

}  // namespace vigor::robot_gateway
