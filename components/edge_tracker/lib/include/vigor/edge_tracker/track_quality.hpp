#pragma once
// Is the pose after a tracking step good? Tests, each with a reason string when it fails:
//  - enough visible nodes and enough inliers (Tukey weight >= inlier_weight), absolute and as a
//    fraction of the nodes;
//  - small inlier residual (weighted RMS);
//  - a plausible change of pose within one frame;
//  - the projection-angle test (ViSP's "projection error"): at the final pose, the mean angle
//    between the image gradient at each projected node and the node's edge normal must stay
//    below ~25 deg; a model lying off the image's edges sees gradients in random directions;
//  - a finite pose and covariance.
// The score in [0, 1] grows with the inlier fraction and the alignment, and falls with the RMS.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include <vigor/geometry/camera_model.hpp>
#include <vigor/edge_tracker/pose_solver.hpp>

namespace vigor::edge_tracker {

struct QualityConfig {
  // Floors: a pose has 6 degrees of freedom; the node count itself follows the object's size in
  // the image (NodeSamplerConfig), so the tests that matter are relative (inlier fraction here,
  // the contour explained by PoseVerifier before TRACKING).
  int min_nodes = 12;
  int min_inliers = 10;
  double min_inlier_fraction = 0.25;
  double inlier_weight = 0.5;
  double max_residual_px = 2.0;
  double max_translation_per_frame_m = 0.05;
  double max_rotation_per_frame_rad = 0.35;
  double max_projection_angle_deg = 25.0;
  double min_gradient = 8.0;  // grey levels / px: weaker gradients carry no direction
};

struct QualityReport {
  bool lost = true;
  std::string reason;
  double score = 0;
  int nodes = 0;
  int inliers = 0;
  double inlier_fraction = 0;
  double mean_projection_angle_deg = 90;
  double frame_translation_m = 0;
  double frame_rotation_rad = 0;
};

class TrackQuality {
 public:
  explicit TrackQuality(QualityConfig config = {});

  QualityReport assess(const cv::Mat& gray, const std::vector<Measurement>& measurements,
                       const PoseSolution& solution, const Eigen::Isometry3d& frame_start_pose,
                       const geometry::CameraModel& camera) const;

  // Mean angle (degrees) between the image gradient at the nodes projected at `camera_from_object`
  // and their normals, over the nodes whose gradient is at least min_gradient; `counted` of them.
  double mean_projection_angle_deg(const cv::Mat& gray,
                                   const std::vector<Measurement>& measurements,
                                   const Eigen::Isometry3d& camera_from_object,
                                   const geometry::CameraModel& camera, int& counted) const;

  const QualityConfig& config() const { return config_; }

 private:
  QualityConfig config_;
};

}  // namespace vigor::edge_tracker
