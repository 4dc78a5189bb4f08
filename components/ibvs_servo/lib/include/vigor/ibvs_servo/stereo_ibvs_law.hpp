#pragma once
// The stereo image-based servo of paper §3.2 (after Lamiroy et al., ICRA 2000): the rows of every
// camera's image Jacobian J(P) stacked, and the least-squares screw
//
//   [V_R Omega_R] = g (J^T J)^-1 J^T (s* - s)
//
// in the robot base frame (the gateway's screw.frame_id=base). s and s* are in ideal pixels
// (undistorted with the camera's calibration, then through its K), so that the formula's
// pinhole holds; P, the patch in camera coordinates, comes from the patches' positions in the
// base frame (stereo triangulation, patch_points.hpp) and the camera's calibrated pose.
//
// g depends on the error as the eye-in-hand servo's does (damped near the goal), and the screw is
// scaled as a whole (its direction kept) so that the patches' centre moves at most max_linear
// and the effector turns at most max_angular.
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/geometry/se3.hpp"

namespace vigor::ibvs_servo {

struct IbvsGains {
  double gain_near = 1.0;      // 1/s at the goal
  double gain_far = 2.0;       // 1/s far from it
  double error_knee_px = 20;   // rms image error where the gain is 63 % of the way to gain_far
  double max_linear_m_s = 0.05;
  double max_angular_rad_s = 0.15;
  double converged_px = 0.05;  // rms image error under which the servo reports CONVERGED
  std::size_t min_points = 3;  // patches seen (in any camera) below which the screw is zero
};

// One camera's features: ideal pixels by patch id.
struct CameraFeatures {
  Eigen::Isometry3d camera_from_base = Eigen::Isometry3d::Identity();
  double alpha_u = 1, alpha_v = 1;  // K's focal lengths, px
  std::map<std::uint32_t, Eigen::Vector2d> observed, goal;
};

struct IbvsCommand {
  geometry::Vector6d screw = geometry::Vector6d::Zero();  // [V_R Omega_R], base frame
  double error_rms_px = 0, error_max_px = 0;
  std::size_t rows = 0;          // 2 per (camera, patch) used
  std::size_t patches_used = 0;  // distinct patch ids with at least one camera's row
  double gain = 0;
  bool saturated = false, converged = false;
  std::string refusal;           // non-empty: the screw is zero, and why
};

using PixelMap = std::map<std::uint32_t, Eigen::Vector2d>;

// One camera's features from detected (distorted) pixels, by patch id: its calibrated pose and
// focal lengths, and the observed and goal points as ideal pixels (undistorted through `model`,
// then through its K), for which the pinhole of §3.2 holds.
CameraFeatures camera_features(const Eigen::Isometry3d& camera_from_base,
                               const geometry::CameraModel& model, const PixelMap& observed,
                               const PixelMap& goal);

IbvsCommand compute_ibvs_command(const std::vector<CameraFeatures>& cameras,
                                 const std::map<std::uint32_t, Eigen::Vector3d>& points_in_base,
                                 const IbvsGains& gains);

}  // namespace vigor::ibvs_servo
