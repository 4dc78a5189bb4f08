#include "vigor/robot_gateway/motion_guards.hpp"

#include <algorithm>
#include <cmath>

#include "vigor/kinematics/motion_limits.hpp"

namespace vigor::robot_gateway {

namespace {

// Near the halt margin the slow-down would only approach it asymptotically; a creep speed lets
// the arm reach the margin, where the backstop lands it exactly and it halts.
constexpr double kCreep = 0.01;  // rad/s
constexpr double kMinSingularityScale = 0.02;

// Distance (beyond the halt margin) to the limit that joint i moves towards; +inf if at rest.
double room(const JointVector& q, const JointVector& v, int i, const JointLimitGuardConfig& c) {
  if (v[i] > 0) return c.limits.upper[i] - c.halt_margin - q[i];
  if (v[i] < 0) return q[i] - (c.limits.lower[i] + c.halt_margin);
  return std::numeric_limits<double>::infinity();
}

}  // namespace

double singularity_scale(double condition_now, double condition_ahead,
                         const SingularityGuardConfig& c) {
  const bool leaving = condition_ahead < condition_now;
  const double m = leaving ? c.leaving_multiplier : 1.0;
  const double slow = c.slow * m, halt = c.halt * m;
  if (!std::isfinite(condition_now) || condition_now >= halt) return 0.0;
  if (condition_now <= slow) return 1.0;
  const double s = (halt - condition_now) / (halt - slow);
  // The linear ramp would only approach `halt` asymptotically: the last 2 % is a firm halt.
  return s < kMinSingularityScale ? 0.0 : s;
}

double joint_limit_scale(const JointVector& q, const JointVector& v,
                         const JointLimitGuardConfig& c) {
  double s = 1.0;
  const double zone = c.slow_margin - c.halt_margin;
  for (int i = 0; i < kinematics::kJointCount; ++i) {
    const double speed = std::fabs(v[i]);
    if (speed == 0) continue;
    const double d = room(q, v, i, c);
    if (d <= 0) return 0.0;  // inside the halt margin and still heading for the limit
    const double ramp = c.limits.max_speed[i] * std::min(1.0, d / zone);
    const double braking = std::sqrt(2.0 * c.deceleration[i] * d);
    const double allowed = std::max(std::min(ramp, braking), kCreep);
    if (speed > allowed) s = std::min(s, allowed / speed);
  }
  return s;
}

double joint_limit_backstop(const JointVector& q, const JointVector& v, double dt,
                            const JointLimitGuardConfig& c) {
  double s = 1.0;
  for (int i = 0; i < kinematics::kJointCount; ++i) {
    const double step = std::fabs(v[i]) * dt;
    if (step == 0) continue;
    const double d = room(q, v, i, c);
    if (d <= 0) return 0.0;
    if (step > d) s = std::min(s, d / step);
  }
  return s;
}

GuardedVelocity apply_motion_guards(const GuardInputs& in, const MotionGuardConfig& c) {
  GuardedVelocity out;
  JointVector target = in.desired;
  if (c.on.velocity) {
    const double s = kinematics::saturation_factor(target, c.max_speed);
    if (s < 1.0) {
      target *= s;
      out.active_limits |= limit::kVelocity;
    }
  }
  if (c.on.singularity && in.cartesian) {
    const double s = singularity_scale(in.condition_now, in.condition_ahead, c.singularity);
    if (s < 1.0) {
      target *= s;
      out.active_limits |= limit::kSingularity;
    }
  }
  if (c.on.joint_limits) {
    const double s = joint_limit_scale(in.q, target, c.joint_limits);
    if (s < 1.0) {
      target *= s;
      out.active_limits |= limit::kJointPosition;
    }
  }
  JointVector v = target;
  if (c.on.acceleration) {
    v = kinematics::limit_change(in.previous, target, c.acceleration * in.dt);
    if ((v - target).cwiseAbs().maxCoeff() > 1e-12) out.active_limits |= limit::kAcceleration;
  }
  if (c.on.joint_limits) {
    const double s = joint_limit_backstop(in.q, v, in.dt, c.joint_limits);
    if (s < 1.0) {
      v *= s;
      out.active_limits |= limit::kJointPosition;
    }
  }
  out.qdot = v;
  return out;
}

}  // namespace vigor::robot_gateway
