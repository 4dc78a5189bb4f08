#pragma once
// The eye-in-hand control law of paper §2.4 (eqs. 13-15), with a magnitude-dependent gain and a
// direction-preserving velocity clamp.
//
// E = camera_from_object now, E_t = camera_from_object at the taught target.
//   T = E E_t^-1                                   (eq. 13)  current_camera_from_target_camera
//   t_i = T_i4                                     (eq. 14)  where the target camera is
//   r = so3_log(R_T)                               (eq. 15)  the paper's arcsine of the skew part
//                                                            is wrong past 90 deg; the full log
//                                                            (atan2) is not
// The camera's body twist is (v, w) = lambda (t, r). With it, d|t|^2/dt = -2 lambda |t|^2 (the
// rotation term turns t without changing its length) and the rotation angle decays as
// exp(-lambda t): every step reduces the error, which tests/servo proves for the sign convention
// of vigor::geometry (standard generators; the paper's printed G4-G6 are their negatives).
#include <Eigen/Geometry>

#include "vigor/geometry/se3.hpp"

namespace vigor::pose_servo {

struct PoseServoGains {
  // lambda(e) = gain_near + (gain_far - gain_near) (1 - exp(-e / error_knee)), where
  // e = max(|t| / translation_scale_m, |r| / rotation_scale_rad): damped near the goal for
  // precision, quicker far from it (paper §2.4).
  double gain_near = 1.0;  // 1/s
  double gain_far = 2.0;   // 1/s
  double error_knee = 1.0;
  double translation_scale_m = 0.01;
  double rotation_scale_rad = 0.0872664626;  // 5 deg
  double max_linear_m_s = 0.10;   // clamp (paper: "for safety and against latency")
  double max_angular_rad_s = 0.35;
  double converged_translation_m = 0.0001;
  double converged_rotation_rad = 0.000872664626;  // 0.05 deg
};

struct PoseError {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // t of eq. 14, m
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();     // r of eq. 15, rad
  double translation_m() const { return translation.norm(); }
  double rotation_rad() const { return rotation.norm(); }
};

struct ServoCommand {
  geometry::Vector6d twist = geometry::Vector6d::Zero();  // camera body twist (v, w)
  double gain = 0;
  bool saturated = false;
  bool converged = false;
  PoseError error;
};

PoseError pose_error(const Eigen::Isometry3d& camera_from_object,
                     const Eigen::Isometry3d& target_camera_from_object);

double magnitude_gain(const PoseError& error, const PoseServoGains& gains);

// Scales the whole twist by one factor so that |v| <= max_linear and |w| <= max_angular: the
// direction of the screw is kept. Sets *saturated when it scaled.
geometry::Vector6d saturate(const geometry::Vector6d& twist, double max_linear,
                            double max_angular, bool* saturated = nullptr);

ServoCommand compute_command(const Eigen::Isometry3d& camera_from_object,
                             const Eigen::Isometry3d& target_camera_from_object,
                             const PoseServoGains& gains);

}  // namespace vigor::pose_servo
