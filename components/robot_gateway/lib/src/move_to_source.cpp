#include "vigor/robot_gateway/move_to_source.hpp"

namespace vigor::robot_gateway {

MoveToSource::MoveToSource(const GatewayParameters& params, const MotionGuardConfig& guards)
    : params_(params), guards_(guards) {}

std::string MoveToSource::refusal(const JointVector& goal) const {
  const auto& L = guards_.joint_limits.limits;
  const double m = params_.joint_limit_halt_margin;
  for (int i = 0; i < kinematics::kJointCount; ++i) {
    if (goal[i] < L.lower[i] + m || goal[i] > L.upper[i] - m) {
      return "joint " + std::to_string(i + 1) + " target " + std::to_string(goal[i]) +
             " rad is not inside its limits less the halt margin";
    }
  }
  return "";
}

double MoveToSource::start(const JointVector& q, const JointVector& goal, uint64_t t_ns) {
  move_ = kinematics::JointTrapezoid(q, goal, guards_.max_speed * params_.move_speed_fraction,
                                     JointVector::Constant(params_.move_acceleration));
  start_ns_ = t_ns;
  return move_.duration();
}

MotionDemand MoveToSource::demand(const JointVector& q, uint64_t t_ns) const {
  const double t = controller_seconds(start_ns_, t_ns);
  const JointVector error = move_.position(t) - q;
  MotionDemand d;
  if (t >= move_.duration() && (move_.goal() - q).cwiseAbs().maxCoeff() <= params_.move_tolerance) {
    d.report.event = MotionEvent::kArrived;
    return d;
  }
  if (t > move_.duration() + params_.move_settle_timeout_s) {
    d.report = {MotionEvent::kNotArrived,
                "move-to did not arrive: error " +
                    std::to_string((move_.goal() - q).cwiseAbs().maxCoeff()) + " rad"};
    return d;
  }
  d.qdot = move_.velocity(t) + params_.move_position_gain * error;
  return d;
}

}  // namespace vigor::robot_gateway
