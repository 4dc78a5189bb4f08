#include "vigor/pose_servo/pose_servo_law.hpp"

#include <algorithm>
#include <cmath>

namespace vigor::pose_servo {

PoseError pose_error(const Eigen::Isometry3d& camera_from_object,
                     const Eigen::Isometry3d& target_camera_from_object) {
  const Eigen::Isometry3d T = camera_from_object * target_camera_from_object.inverse();  // eq. 13
  PoseError e;
  e.translation = T.translation();             // eq. 14
  e.rotation = geometry::so3_log(T.linear());  // eq. 15, full log
  return e;
}

double magnitude_gain(const PoseError& error, const PoseServoGains& g) {
  const double e = std::max(error.translation_m() / g.translation_scale_m,
                            error.rotation_rad() / g.rotation_scale_rad);
  return g.gain_near + (g.gain_far - g.gain_near) * (1.0 - std::exp(-e / g.error_knee));
}

geometry::Vector6d saturate(const geometry::Vector6d& twist, double max_linear,
                            double max_angular, bool* saturated) {
  const double v = twist.head<3>().norm();
  const double w = twist.tail<3>().norm();
  double scale = 1.0;
  if (v > max_linear) scale = std::min(scale, max_linear / v);
  if (w > max_angular) scale = std::min(scale, max_angular / w);
  if (saturated) *saturated = scale < 1.0;
  return twist * scale;
}

ServoCommand compute_command(const Eigen::Isometry3d& camera_from_object,
                             const Eigen::Isometry3d& target_camera_from_object,
                             const PoseServoGains& gains) {
  ServoCommand c;
  c.error = pose_error(camera_from_object, target_camera_from_object);
  c.converged = c.error.translation_m() <= gains.converged_translation_m &&
                c.error.rotation_rad() <= gains.converged_rotation_rad;
  c.gain = magnitude_gain(c.error, gains);
  geometry::Vector6d raw;
  raw << c.gain * c.error.translation, c.gain * c.error.rotation;
  c.twist = saturate(raw, gains.max_linear_m_s, gains.max_angular_rad_s, &c.saturated);
  return c;
}

}  // namespace vigor::pose_servo
