#pragma once
// Maps another host's stamps onto this host's clock, for a computation that compares stamps from
// both (the tracker's joint prediction looks up the robot's joints at the instant of its own
// camera's image). The offset is the smallest (arrival here - stamp there) over a sliding window:
// the two clocks' offset plus the quickest transit seen, which on a LAN is well under a
// millisecond. Nothing safety-related uses it: deadlines are measured on one host's clock.
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

namespace vigor::runtime {

class RemoteClock {
 public:
  explicit RemoteClock(int64_t window_ns = 5'000'000'000) : window_ns_(window_ns) {}

  // A sample stamped `remote_ns` by its sender arrived here at `local_ns` (this host's clock).
  void observe(int64_t remote_ns, int64_t local_ns) {
    const int64_t offset = local_ns - remote_ns;
    // A monotone deque: each entry is the minimum of the window from it on.
    while (!window_.empty() && window_.back().second >= offset) window_.pop_back();
    window_.emplace_back(local_ns, offset);
    while (window_.front().first < local_ns - window_ns_) window_.pop_front();
  }

  std::optional<int64_t> offset_ns() const {
    if (window_.empty()) return std::nullopt;
    return window_.front().second;
  }
  // `remote_ns` on this host's clock (unchanged until a sample was observed).
  int64_t to_local(int64_t remote_ns) const { return remote_ns + offset_ns().value_or(0); }

 private:
  int64_t window_ns_;
  std::deque<std::pair<int64_t, int64_t>> window_;  // (arrival, offset)
};

}  // namespace vigor::runtime
