#pragma once
// JOGGING's motion source: the operator's joint or Cartesian jog, held while the requests keep
// coming (a deadman: none for jog.deadman_ms reports the release). Joint jogs are saturated per
// joint to jog.joint_speed; Cartesian ones (a flange twist in the base frame) to jog.linear /
// jog.angular, direction kept.
#include "vigor/robot_gateway/clock.hpp"
#include "vigor/robot_gateway/gateway_parameters.hpp"
#include "vigor/robot_gateway/motion_source.hpp"
#include "vigor/robot_gateway/screw_mapper.hpp"

namespace vigor::robot_gateway {

class JogSource {
 public:
  JogSource(const GatewayParameters& params, const ScrewMapper& mapper);

  void jog_joints(const JointVector& velocity, Nanoseconds now);  // rad/s, finite
  void jog_cartesian(const Twist& base_twist, Nanoseconds now);   // finite

  MotionDemand demand(const JointVector& q, Nanoseconds now) const;

 private:
  const GatewayParameters& params_;
  const ScrewMapper& mapper_;
  bool cartesian_ = false;
  JointVector joints_ = JointVector::Zero();
  Twist twist_ = Twist::Zero();
  Nanoseconds time_{0};
};

}  // namespace vigor::robot_gateway
