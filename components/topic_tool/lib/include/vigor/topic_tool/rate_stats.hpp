#pragma once
// Arrival-rate statistics over a sliding window of samples, as `ros2 topic hz` prints them:
// mean rate, and min / max / standard deviation of the intervals between samples.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

namespace vigor::topic_tool {

struct RateReport {
  double rate_hz = 0;  // 1 / mean interval
  double mean_s = 0;
  double min_s = 0;
  double max_s = 0;
  double std_s = 0;      // population standard deviation of the intervals
  size_t intervals = 0;  // in the window
};

class RateStats {
 public:
  // `window`: intervals kept (the last window + 1 arrival times).
  explicit RateStats(size_t window);

  // Arrival time of a sample, ns on any clock. A time earlier than the previous one (the clock
  // was set back) restarts the window.
  void add(int64_t time_ns);
  // nullopt until two samples arrived.
  std::optional<RateReport> report() const;
  uint64_t total() const { return total_; }

 private:
  size_t window_;
  std::deque<int64_t> times_;
  uint64_t total_ = 0;
};

}  // namespace vigor::topic_tool
