#pragma once
// MOVING's motion source: a synchronised joint trapezoid from the measured joints to a goal, at
// motion.move_speed_fraction of the gateway's joint speeds, tracked with a proportional term.
// Reports the arrival (every joint within move.tolerance once the trapezoid has ended) or, after
// move.settle_timeout_s more, the failure to arrive.
#include <string>

#include "vigor/robot_gateway/gateway_parameters.hpp"
#include "vigor/robot_gateway/motion_guards.hpp"
#include "vigor/robot_gateway/motion_source.hpp"
#include "vigor/kinematics/motion_limits.hpp"

namespace vigor::robot_gateway {

class MoveToSource {
 public:
  MoveToSource(const GatewayParameters& params, const MotionGuardConfig& guards);

  // Why `goal` cannot be moved to (outside a joint's limits less the halt margin), "" if it can.
  std::string refusal(const JointVector& goal) const;
  // From the measured joints `q` at controller time `t_ns`. Returns the trapezoid's duration, s.
  double start(const JointVector& q, const JointVector& goal, uint64_t t_ns);

  MotionDemand demand(const JointVector& q, uint64_t t_ns) const;

 private:
  const GatewayParameters& params_;
  const MotionGuardConfig& guards_;
  kinematics::JointTrapezoid move_;
  uint64_t start_ns_ = 0;
};

}  // namespace vigor::robot_gateway
