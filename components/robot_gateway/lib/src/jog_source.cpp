#include "vigor/robot_gateway/jog_source.hpp"

#include <chrono>

#include "vigor/kinematics/motion_limits.hpp"

namespace vigor::robot_gateway {

JogSource::JogSource(const GatewayParameters& params, const ScrewMapper& mapper)
    : params_(params), mapper_(mapper) {}

void JogSource::jog_joints(const JointVector& velocity, Nanoseconds now) {
  cartesian_ = false;
  joints_ = kinematics::saturate(velocity, JointVector::Constant(params_.jog_joint_speed));
  twist_.setZero();
  time_ = now;
}

void JogSource::jog_cartesian(const Twist& base_twist, Nanoseconds now) {
  cartesian_ = true;
  joints_.setZero();
  twist_ = base_twist * twist_scale(base_twist, params_.jog_linear, params_.jog_angular);
  time_ = now;
}

MotionDemand JogSource::demand(const JointVector& q, Nanoseconds now) const {
  if (now - time_ > std::chrono::milliseconds(static_cast<int64_t>(params_.jog_deadman_ms))) {
    MotionDemand d;
    d.report.event = MotionEvent::kDeadmanReleased;
    return d;
  }
  if (!cartesian_) {
    MotionDemand d;
    d.qdot = joints_;
    return d;
  }
  return cartesian_demand(mapper_, q, mapper_.joints_from_base_twist(q, twist_));
}

}  // namespace vigor::robot_gateway
