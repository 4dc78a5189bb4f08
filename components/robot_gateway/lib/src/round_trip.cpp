#include "vigor/robot_gateway/round_trip.hpp"

namespace vigor::robot_gateway {

RoundTripClock::RoundTripClock(std::size_t capacity) : ring_(capacity == 0 ? 1 : capacity) {}

void RoundTripClock::published(int64_t stamp_ns, Nanoseconds at) {
  ring_[next_] = {stamp_ns, at};
  next_ = (next_ + 1) % ring_.size();
}

std::optional<Nanoseconds> RoundTripClock::round_trip(int64_t stamp_ns, Nanoseconds now) const {
  if (stamp_ns == 0) return std::nullopt;
  // Newest first: a servo echoes a state a few cycles old.
  for (std::size_t i = 1; i <= ring_.size(); ++i) {
    const Entry& e = ring_[(next_ + ring_.size() - i) % ring_.size()];
    if (e.stamp_ns == stamp_ns) return now - e.at;
  }
  return std::nullopt;
}

}  // namespace vigor::robot_gateway
