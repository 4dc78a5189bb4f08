#pragma once
// Figures of the eye-in-hand experiments (paper §2.5.2): the spread of repeated final poses about
// their mean, their mean offset from a reference, and a circle fitted to positions in 3-D.

#include <Eigen/Geometry>
#include <vector>

#include "vigor/geometry/pose_mean.hpp"

namespace vigor::experiments {

// The spread of repeated final poses about their mean.
using geometry::PoseSpread;
using geometry::spread_about_mean;

struct PoseOffset {
  double translation_m = 0, rotation_rad = 0;
};
// |t_a - t_b| and the angle of R_a R_b^T.
PoseOffset pose_offset(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

struct CircleFit {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // of the best plane (unit)
  double radius = 0;
  double rms_residual = 0;  // r.m.s. 3-D distance of the points to the circle
  double max_residual = 0;
  double rms_out_of_plane = 0;
};

// Plane then circle: the least-squares plane through the points (SVD), the points projected on
// it, an algebraic circle (Kasa) refined by Gauss-Newton on the geometric distance; residuals are
// the 3-D distances of the points to the fitted circle. Needs >= 3 points, not all on a line
// (throws std::invalid_argument).
CircleFit fit_circle_3d(const std::vector<Eigen::Vector3d>& points);

}  // namespace vigor::experiments
