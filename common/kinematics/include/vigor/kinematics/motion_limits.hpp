#pragma once
// Joint-space limits that keep the direction of motion: a whole vector is scaled by ONE factor,
// so the arm follows the commanded path more slowly instead of drifting off it (clipping each
// joint alone would change the direction). Shared by the controller simulator and the gateway.

#include "vigor/kinematics/types.hpp"

namespace vigor::kinematics {

// The largest s in [0, 1] with |s v_i| <= limit_i for every i (limit_i > 0).
double saturation_factor(const JointVector& v, const JointVector& limit);
// v scaled by saturation_factor(v, limit).
JointVector saturate(const JointVector& v, const JointVector& limit);

// current + s (target - current) with the largest s in [0, 1] keeping |change_i| <= max_change_i.
JointVector limit_change(const JointVector& current, const JointVector& target,
                         const JointVector& max_change);

// A stop along the current direction: v(t) = v0 (1 - t / T) with T = max_i |v0_i| / a_i, so every
// joint decelerates at most at a_i and all reach zero together at T.
class StopRamp {
 public:
  StopRamp() = default;
  StopRamp(const JointVector& v0, const JointVector& deceleration);
  JointVector velocity(double t_since_start) const;
  double duration() const { return duration_; }

 private:
  JointVector v0_ = JointVector::Zero();
  double duration_ = 0;
};

// A synchronised trapezoidal move: every joint starts and arrives together on the straight line
// from start to goal in joint space; path parameter s(t) in [0, 1] with a trapezoidal (or
// triangular, for short moves) speed profile limited by max_speed_i and max_accel_i.
class JointTrapezoid {
 public:
  JointTrapezoid() = default;
  JointTrapezoid(const JointVector& start, const JointVector& goal, const JointVector& max_speed,
                 const JointVector& max_accel);
  double duration() const { return duration_; }
  JointVector position(double t) const;
  JointVector velocity(double t) const;
  const JointVector& goal() const { return goal_; }

 private:
  double s(double t) const;
  double s_dot(double t) const;
  JointVector start_ = JointVector::Zero(), goal_ = JointVector::Zero();
  double peak_rate_ = 0, accel_ = 0, accel_time_ = 0, duration_ = 0;
};

}  // namespace vigor::kinematics
