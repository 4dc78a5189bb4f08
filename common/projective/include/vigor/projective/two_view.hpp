#pragma once
// One stereo pair of an uncalibrated rig, reconstructed projectively (Hartley & Zisserman 2003,
// ch. 9-12): the fundamental matrix by RANSAC with a tight threshold, refined by the Gold
// Standard (maximum likelihood over the right camera and the points, in pixels, in both images);
// the canonical cameras P = [I | 0], P' = [[e']_x F | e'] (in Hartley-normalised image
// coordinates, so that the reconstruction is well conditioned); the points as unit 4-vectors.
// The frame of the reconstruction is one arbitrary projective basis of P^3: only what is
// invariant to it (the images of transferred points) is meaningful.
#include <Eigen/Core>
#include <vector>

#include "vigor/projective/homogeneous.hpp"

namespace vigor::projective {

struct TwoViewOptions {
  double ransac_threshold_px = 0.5;  // a match's distance to its epipolar line, both images
  double confidence = 0.9999;
  int max_iterations = 5000;
  std::size_t min_matches = 8;  // below this F is not estimated
  // The matches must show more parallax than this against the best plane homography (rms, px):
  // points near one plane leave F undetermined though RANSAC still returns one.
  double min_parallax_px = 1.0;
  double floor_sigma_px = 0.01;  // the a-posteriori pixel sigma is never below this
};

struct TwoViewReconstruction {
  Eigen::Matrix3d fundamental = Eigen::Matrix3d::Zero();       // pixels: x_r^T F x_l = 0
  Matrix34 left = Matrix34::Zero(), right = Matrix34::Zero();  // pixels <- projective frame
  std::vector<Eigen::Vector4d> points;  // unit 4-vectors, one per match (zero for an outlier)
  std::vector<bool> inlier;
  double rms_px = 0;        // reprojection residual over the inliers' four coordinates
  double sigma_px = 0;      // a-posteriori pixel sigma of one coordinate
  double plane_rms_px = 0;  // the best plane homography's transfer residual: the parallax
  std::size_t inlier_count() const;
};

// Throws Refusal with the reason (too few matches, points collinear or near one plane, no F
// with enough inliers). left[i] and right[i] are one point seen in the two images.
TwoViewReconstruction reconstruct_two_view(const std::vector<Eigen::Vector2d>& left,
                                           const std::vector<Eigen::Vector2d>& right,
                                           const TwoViewOptions& options = {});

// The canonical cameras of F (in whatever image coordinates F is in): [I | 0] and
// [[e']_x F | e'], e' the right epipole (F^T e' = 0, a unit 3-vector, finite or not).
std::pair<Matrix34, Matrix34> canonical_cameras(const Eigen::Matrix3d& F);

struct TriangulatedPoint {
  Eigen::Vector4d point = Eigen::Vector4d::Zero();       // unit 4-vector
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();  // of `point`, rank 3 (tangent to it)
  double rms_px = 0;
};

// The optimal triangulation of one match for two known cameras: the point minimising the
// reprojection error in pixels in both images (the maximum-likelihood estimate Hartley-Sturm's
// polynomial also finds), from the linear solution, with the covariance sigma_px implies.
TriangulatedPoint triangulate_optimal(const Matrix34& left, const Matrix34& right,
                                      const Eigen::Vector2d& x_left, const Eigen::Vector2d& x_right,
                                      double sigma_px);

// The linear (DLT) triangulation of a point seen by several cameras, a unit 4-vector.
Eigen::Vector4d triangulate_linear(const std::vector<Matrix34>& cameras,
                                   const std::vector<Eigen::Vector2d>& pixels);

}  // namespace vigor::projective
