#pragma once
// The mean of a set of nearby poses and their spread about it: what teaching by showing averages
// (pose_servo's teach window) and what the repeatability experiment reports (paper §2.5.2).

#include <Eigen/Geometry>
#include <vector>

namespace vigor::geometry {

struct PoseSpread {
  Eigen::Isometry3d mean = Eigen::Isometry3d::Identity();
  double rms_translation_m = 0;  // sqrt(mean |t_i - mean t|^2)
  double rms_rotation_rad = 0;   // same for the rotation vectors about the mean rotation
};

// Translation: about the mean translation. Rotation: the rotation vectors log(R_i R_0^T) about
// their mean (R_0 the first pose; exact enough for sub-degree spreads). Throws
// std::invalid_argument when `poses` is empty.
PoseSpread spread_about_mean(const std::vector<Eigen::Isometry3d>& poses);

}  // namespace vigor::geometry
