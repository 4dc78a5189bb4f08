#include "vigor/robot_gateway/screw_source.hpp"

#include <chrono>

#include "vigor/robot_gateway/motion_guards.hpp"

namespace vigor::robot_gateway {

ScrewSource::ScrewSource(const GatewayParameters& params, const ScrewMapper& mapper)
    : params_(params), mapper_(mapper) {}

std::string ScrewSource::refusal(const ScrewInput& screw) const {
  if (screw.frame_id != params_.screw_frame) {
    return "frame id '" + screw.frame_id + "' is not '" + params_.screw_frame + "'";
  }
  if (!screw.twist.allFinite()) return "a component is NaN or infinite";
  const double v = screw.twist.head<3>().norm(), w = screw.twist.tail<3>().norm();
  if (v > params_.refuse_linear) {
    return "linear speed " + std::to_string(v) + " m/s exceeds screw.refuse_linear " +
           std::to_string(params_.refuse_linear);
  }
  if (w > params_.refuse_angular) {
    return "angular speed " + std::to_string(w) + " rad/s exceeds screw.refuse_angular " +
           std::to_string(params_.refuse_angular);
  }
  return "";
}

void ScrewSource::arm(Nanoseconds now) {
  screw_.setZero();
  screw_time_.reset();
  armed_time_ = now;
}

void ScrewSource::accept(const Twist& twist, Nanoseconds now) {
  screw_ = twist;
  screw_time_ = now;
}

MotionDemand ScrewSource::demand(const JointVector& q, Nanoseconds now, double cycle_s) const {
  const Nanoseconds since = now - screw_time_.value_or(armed_time_);
  // The command computed now acts at the controller's next cycle: the stop begins with it when
  // the deadline runs out before then, so that the arm starts to slow down within the deadline
  // plus one cycle of the last valid screw (issue 4's bound), not plus two.
  const auto deadline = std::chrono::duration_cast<Nanoseconds>(
      std::chrono::duration<double, std::milli>(params_.deadline_ms));
  const auto one_cycle =
      std::chrono::duration_cast<Nanoseconds>(std::chrono::duration<double>(cycle_s));
  if (params_.guard_deadline && since + one_cycle > deadline) {
    MotionDemand d;
    d.report = {MotionEvent::kDeadlineMissed,
                "command deadline: no valid screw for " +
                    std::to_string(static_cast<double>(since.count()) * 1e-6) + " ms"};
    return d;
  }
  // The clamp acts on the flange's own motion in both frames: for a base-frame screw, on the
  // velocity of the flange origin, not on V_R (the velocity of the point at the base origin,
  // which w alone makes large at the RX90's reach).
  const bool base = params_.screw_frame == kBaseFrame;
  const Twist moving = base ? mapper_.base_twist_from_spatial(q, screw_) : screw_;
  const double s = twist_scale(moving, params_.max_linear, params_.max_angular);
  const Twist clamped = params_.guard_velocity ? Twist(moving * s) : moving;
  MotionDemand d = cartesian_demand(mapper_, q,
                                    base ? mapper_.joints_from_base_twist(q, clamped)
                                         : mapper_.joints_from_camera_twist(q, clamped));
  if (s < 1.0 && params_.guard_velocity) d.limits |= limit::kVelocity;
  return d;
}

}  // namespace vigor::robot_gateway
