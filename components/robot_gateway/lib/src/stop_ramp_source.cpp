#include "vigor/robot_gateway/stop_ramp_source.hpp"

namespace vigor::robot_gateway {

void StopRampSource::start(const JointVector& last_command, uint64_t t_ns) {
  ramp_ = kinematics::StopRamp(last_command, deceleration_);
  start_ns_ = t_ns;
}

MotionDemand StopRampSource::demand(uint64_t t_ns) const {
  MotionDemand d;
  d.qdot = ramp_.velocity(controller_seconds(start_ns_, t_ns));
  if (d.qdot.isZero(0)) d.report.event = MotionEvent::kAtRest;
  return d;
}

}  // namespace vigor::robot_gateway
