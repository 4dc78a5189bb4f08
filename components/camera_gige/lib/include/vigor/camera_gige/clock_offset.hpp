#pragma once
// Maps a camera's timestamps into host time.
//
// Each frame gives one sample d = host_receive_time - camera_timestamp = offset + delay, where
// delay >= 0 is transmission and scheduling latency. The minimum of d over a sliding window is
// the offset plus the smallest delay seen, which jitter cannot move (jitter only adds delay);
// the window lets the estimate follow a slow drift between the two clocks.

#include <cstdint>
#include <deque>

namespace vigor::camera_gige {

class ClockOffsetEstimator {
 public:
  explicit ClockOffsetEstimator(std::int64_t window_ns) : window_ns_(window_ns) {}

  // Adds a sample and returns `camera_ns` mapped to host time.
  std::int64_t to_host(std::int64_t camera_ns, std::int64_t host_receive_ns);

  // Current offset (host - camera) in ns; 0 before the first sample.
  std::int64_t offset_ns() const { return samples_.empty() ? 0 : samples_.front().offset_ns; }
  bool has_estimate() const { return !samples_.empty(); }
  // Forget everything (after a reconnect the camera clock may have restarted).
  void reset() { samples_.clear(); }

 private:
  struct Sample {
    std::int64_t host_ns;
    std::int64_t offset_ns;
  };
  std::int64_t window_ns_;
  // Monotonic queue: offsets increase from front to back, so the front is the window minimum.
  std::deque<Sample> samples_;
};

}  // namespace vigor::camera_gige
