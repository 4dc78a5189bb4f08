#pragma once
// The gate between INITIALISING and TRACKING: no wrong pose reported as good. A fit that passes
// TrackQuality's per-frame tests may still sit on the wrong edges (a cube's image turned by one
// face, the model locked on a shadow): its residual is small because the robust fit ignores the
// nodes it cannot explain. Before the first TRACKING frame, and again after each LOST, the pose
// must show on every confirming frame that
//   - it explains the visible contour: most nodes on the visible model edges found their image
//     edge (inliers / nodes);
//   - the image agrees with it where no edge was searched for: at the projected nodes the image
//     gradient is strong and points along the model's edge normal (a pose off the edges sees
//     gradients of random direction, of which ~22 % fall within 20 deg);
//   - it is stable: between consecutive frames the model's nodes move in the image by no more
//     than the predicted motion explains (joints, or constant velocity) plus max_jump_px.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>
#include <vigor/edge_tracker/edge_term.hpp>
#include <vigor/geometry/camera_model.hpp>

namespace vigor::edge_tracker {

struct VerificationConfig {
  // Right poses explain 0.99 of a clean box's contour, with every node on an aligned gradient;
  // wrong poses that a distractor nearby let pass TrackQuality explained 0.32-0.72 with 0.28-0.63
  // aligned (tests/tracking/test_verification_gate.cpp). The price: a start with more than a
  // quarter of the contour hidden (15 % of the view occluded hid 34 %) stays INITIALISING until
  // the view clears; an occluder arriving while TRACKING is not gated.
  double min_contour_explained = 0.75;  // inlier nodes / nodes on the visible model edges
  double min_gradient_agreement = 0.7;  // nodes on an aligned image gradient / all nodes
  double agreement_angle_deg = 20;      // gradient within this of the edge normal: aligned
  double min_gradient = 8;              // grey levels / px: weaker gradients carry no direction
  double max_jump_px = 3;               // RMS node motion left after the predicted motion (px)
  double inlier_weight = 0.5;           // Tukey weight of an inlier (as TrackQuality's)
};

struct Verification {
  bool passed = false;
  std::string reason;  // why not, when !passed
  double contour_explained = 0;
  double gradient_agreement = 0;
  std::optional<double> jump_px;  // without a previous frame: none
  double score = 0;               // contour_explained * gradient_agreement, for ranking fits
};

class PoseVerifier {
 public:
  // Throws std::invalid_argument for fractions outside [0, 1] or non-positive limits.
  explicit PoseVerifier(VerificationConfig config = {});

  // One frame's evidence for `camera_from_object`, fitted to `measurements` with `weights`.
  Verification verify(const cv::Mat& gray, const std::vector<Measurement>& measurements,
                      const std::vector<double>& weights,
                      const Eigen::Isometry3d& camera_from_object,
                      const geometry::CameraModel& camera) const;
  // Adds the stability test: `expected` is where the previous frame's pose and the predicted
  // motion put the object at this frame.
  void check_stability(Verification& verification, const std::vector<Measurement>& measurements,
                       const Eigen::Isometry3d& camera_from_object,
                       const Eigen::Isometry3d& expected,
                       const geometry::CameraModel& camera) const;

  const VerificationConfig& config() const { return config_; }

 private:
  VerificationConfig config_;
};

}  // namespace vigor::edge_tracker
