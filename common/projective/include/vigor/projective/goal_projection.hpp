#pragma once
// Paper §3.3, phases 2 and 3: a reference point (an effector control patch reconstructed in the
// reference frame at the taught position) transferred into the current frame by H and
// back-projected into a current camera: one goal image point s*, with the covariance that H's
// and the reference point's own uncertainty give it (first order).
#include <Eigen/Core>

#include "vigor/projective/homogeneous.hpp"
#include "vigor/projective/space_homography.hpp"

namespace vigor::projective {

struct GoalPoint {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // px^2
  double sigma_px = 0;  // the standard deviation along the worst direction: sqrt(max eigenvalue)
  bool valid = false;   // false: the transferred point has no finite image in this camera
};

GoalPoint project_transferred(const Matrix34& camera, const Eigen::Matrix4d& H,
                              const Matrix16& H_covariance, const Eigen::Vector4d& reference_point,
                              const Eigen::Matrix4d& point_covariance);

}  // namespace vigor::projective
