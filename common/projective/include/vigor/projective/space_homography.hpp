#pragma once
// The 4x4 homography between two projective reconstructions of one rigid scene (paper §3.4,
// after Csurka & Horaud, INRIA RR-3468, 1998): S2 = H S1 up to one scale per point. Exactly
// from five points through the matrices T taking the canonical projective basis onto each set
// (H = T2 T1^-1); robustly from n >= 5 by RANSAC over such five-point solutions, the normalised
// DLT on the inliers (all six bilinear rows per point), then maximum likelihood in pixels in all
// four images over H and the points.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "vigor/projective/homogeneous.hpp"

namespace vigor::projective {

using Matrix16 = Eigen::Matrix<double, 16, 16>;

// A projective reconstruction with what was measured: points[i] seen at x_left[i], x_right[i].
struct ObservedReconstruction {
  Matrix34 left = Matrix34::Zero(), right = Matrix34::Zero();  // pixels <- projective frame
  std::vector<Eigen::Vector4d> points;
  std::vector<Eigen::Vector2d> x_left, x_right;
};

// T with T e_i ~ P_i (i = 1..4) and T (1,1,1,1)^T ~ P_5: columns lambda_i P_i, lambda =
// (P_1 .. P_4)^-1 P_5. Throws Refusal when four of the five points are (nearly) coplanar,
// which is when they are no projective basis: the unit 4-vectors of any four span a volume
// (|det|) below 1e-3 (points as they come: homography_from_five whitens them first).
Eigen::Matrix4d basis_transform(const std::array<Eigen::Vector4d, 5>& points);

// The H with S2_i ~ H S1_i for five points in general position: T2 T1^-1. Unit Frobenius norm.
// Throws Refusal naming the degenerate set.
Eigen::Matrix4d homography_from_five(const std::array<Eigen::Vector4d, 5>& s1,
                                     const std::array<Eigen::Vector4d, 5>& s2);

// The normalised DLT over n >= 5 correspondences (each set whitened, homography.hpp); unit norm.
Eigen::Matrix4d homography_dlt(const std::vector<Eigen::Vector4d>& s1,
                               const std::vector<Eigen::Vector4d>& s2);

struct SpaceHomographyOptions {
  std::size_t min_points = 5;
  double inlier_threshold_px = 1.0;  // a point is an inlier when it reprojects within this in
                                     // each of the four images
  int max_iterations = 2000;         // RANSAC samples at most (fewer when the inliers allow)
  double confidence = 0.9999;
  // The points must show this much parallax against one plane in each pair (rms, px): a
  // homography of P^3 is not determined by coplanar points.
  double min_parallax_px = 1.0;
  double floor_sigma_px = 0.01;
  std::uint64_t seed = 1;
};

struct SpaceHomography {
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();  // current ~ H reference, unit norm
  Matrix16 covariance = Matrix16::Zero();           // of H's column-major entries, rank 15
  std::vector<bool> inlier;                         // per correspondence
  std::vector<Eigen::Vector4d> reference_points;    // refined, reference frame (zero: outlier)
  double rms_px = 0;                                // residual over the inliers in the four images
  double sigma_px = 0;                              // a-posteriori pixel sigma of one coordinate
  std::size_t inlier_count() const;
};

// reference.points[i] and current.points[i] are one scene point. Throws Refusal with the reason:
// fewer than min_points, points collinear or near one plane in either pair, no five-point basis
// with enough inliers.
SpaceHomography estimate_space_homography(const ObservedReconstruction& reference,
                                          const ObservedReconstruction& current,
                                          const SpaceHomographyOptions& options = {});

}  // namespace vigor::projective
