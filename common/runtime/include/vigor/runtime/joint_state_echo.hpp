#pragma once
// What a servo echoes in VelocityScrew.joint_state_stamp_ns: the stamp of the newest
// robot/joint_state it heard. The gateway remembers when it published each state, so the echo
// tells it how long the screw's round trip took on the gateway's own clock (no clock between the
// hosts is trusted). Without a joint state yet, the echo is 0 and the gateway refuses the screw
// when it checks round trips (screw.max_round_trip_ms).
#include <atomic>
#include <cstdint>
#include <string>

#include "vigor/runtime/subscriber.hpp"

namespace vigor::runtime {

class JointStateEcho {
 public:
  JointStateEcho(Participant& participant, const std::string& topic)
      : sub_(participant, topic, QosKind::kState,
             [this](const msg::JointState& m, const SampleMeta&) {
               stamp_.store(m.header().stamp_ns());
             }) {}

  int64_t stamp_ns() const { return stamp_.load(); }

 private:
  std::atomic<int64_t> stamp_{0};
  Subscriber<msg::JointState> sub_;
};

}  // namespace vigor::runtime
