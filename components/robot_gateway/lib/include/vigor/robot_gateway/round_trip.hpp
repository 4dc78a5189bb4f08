#pragma once
// A screw's age measured on the gateway's own clock. Each robot/joint_state the gateway publishes
// is remembered with the moment it was published; a servo echoes the stamp of the newest one it
// had when it sent its screw (VelocityScrew.joint_state_stamp_ns, as KUKA RSI's IPOC). The round
// trip, publish to screw arrival, bounds how old the screw is, whatever the offset between the
// vision PC's clock and this one: no clock synchronisation is trusted for safety.
#include <cstdint>
#include <optional>
#include <vector>

#include "vigor/robot_gateway/clock.hpp"

namespace vigor::robot_gateway {

class RoundTripClock {
 public:
  // `capacity` states remembered: at the controller's 4 ms cycle, 1024 cover 4 s.
  explicit RoundTripClock(std::size_t capacity = 1024);

  void published(int64_t stamp_ns, Nanoseconds at);
  // `now` minus when the state stamped `stamp_ns` was published; nullopt if this gateway did not
  // publish it (a previous gateway's, a forged one) or too long ago to be remembered.
  std::optional<Nanoseconds> round_trip(int64_t stamp_ns, Nanoseconds now) const;

 private:
  struct Entry {
    int64_t stamp_ns = 0;
    Nanoseconds at{0};
  };
  std::vector<Entry> ring_;
  std::size_t next_ = 0;
};

}  // namespace vigor::robot_gateway
