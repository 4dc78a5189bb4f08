#pragma once
// STOPPING's motion source: a controlled stop along the path, from the last command sent down to
// zero at limits.stop_deceleration (kinematics::StopRamp). Reports when the command is zero.
#include "vigor/robot_gateway/motion_source.hpp"
#include "vigor/kinematics/motion_limits.hpp"

namespace vigor::robot_gateway {

class StopRampSource {
 public:
  explicit StopRampSource(const JointVector& deceleration) : deceleration_(deceleration) {}

  // From `last_command`, sent for the controller cycle at `t_ns`: the next command is already
  // one cycle down the ramp.
  void start(const JointVector& last_command, uint64_t t_ns);

  MotionDemand demand(uint64_t t_ns) const;

 private:
  JointVector deceleration_;
  kinematics::StopRamp ramp_;
  uint64_t start_ns_ = 0;
};

}  // namespace vigor::robot_gateway
