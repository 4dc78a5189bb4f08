#include "vigor/kinematics/motion_limits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vigor::kinematics {

double saturation_factor(const JointVector& v, const JointVector& limit) {
  double s = 1.0;
  for (int i = 0; i < kJointCount; ++i) {
    const double a = std::fabs(v[i]);
    if (a > limit[i]) s = std::min(s, limit[i] / a);
  }
  return std::max(s, 0.0);
}

JointVector saturate(const JointVector& v, const JointVector& limit) {
  return v * saturation_factor(v, limit);
}

JointVector limit_change(const JointVector& current, const JointVector& target,
                         const JointVector& max_change) {
  const JointVector change = target - current;
  return current + change * saturation_factor(change, max_change);
}

StopRamp::StopRamp(const JointVector& v0, const JointVector& deceleration) : v0_(v0) {
  for (int i = 0; i < kJointCount; ++i) {
    duration_ = std::max(duration_, std::fabs(v0[i]) / deceleration[i]);
  }
}

JointVector StopRamp::velocity(double t) const {
  if (!(duration_ > 0) || t >= duration_) return JointVector::Zero();
  return v0_ * (1.0 - std::max(t, 0.0) / duration_);
}

JointTrapezoid::JointTrapezoid(const JointVector& start, const JointVector& goal,
                               const JointVector& max_speed, const JointVector& max_accel)
    : start_(start), goal_(goal) {
  // Limits on the path parameter s: |ds/dt| |delta_i| <= max_speed_i, same for acceleration.
  const JointVector delta = (goal - start).cwiseAbs();
  double rate = std::numeric_limits<double>::infinity();
  double accel = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kJointCount; ++i) {
    if (delta[i] > 0) {
      rate = std::min(rate, max_speed[i] / delta[i]);
      accel = std::min(accel, max_accel[i] / delta[i]);
    }
  }
  if (!std::isfinite(rate)) return;  // start == goal: zero duration
  accel_ = accel;
  if (rate * rate / accel >= 1.0) {  // cannot reach the cruise rate: triangular profile
    accel_time_ = std::sqrt(1.0 / accel);
    peak_rate_ = accel * accel_time_;
    duration_ = 2 * accel_time_;
  } else {
    accel_time_ = rate / accel;
    peak_rate_ = rate;
    duration_ = accel_time_ + 1.0 / rate;
  }
}

double JointTrapezoid::s(double t) const {
  if (!(duration_ > 0) || t >= duration_) return 1.0;
  if (t <= 0) return 0.0;
  if (t < accel_time_) return 0.5 * accel_ * t * t;
  const double decel_start = duration_ - accel_time_;
  if (t <= decel_start)
    return 0.5 * accel_ * accel_time_ * accel_time_ + peak_rate_ * (t - accel_time_);
  const double r = duration_ - t;
  return 1.0 - 0.5 * accel_ * r * r;
}

double JointTrapezoid::s_dot(double t) const {
  if (!(duration_ > 0) || t <= 0 || t >= duration_) return 0.0;
  if (t < accel_time_) return accel_ * t;
  if (t <= duration_ - accel_time_) return peak_rate_;
  return accel_ * (duration_ - t);
}

JointVector JointTrapezoid::position(double t) const { return start_ + s(t) * (goal_ - start_); }
JointVector JointTrapezoid::velocity(double t) const { return s_dot(t) * (goal_ - start_); }

}  // namespace vigor::kinematics
