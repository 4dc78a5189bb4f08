#pragma once
// On-line intrinsics over a sequence (paper §2.6). One view constrains (fx, fy, cx, cy) weakly:
// focal length trades against depth, the principal point against rotation. Views from other
// distances and directions break those trades, so the estimate is carried from frame to frame
// as a Gaussian: each frame's joint pose + intrinsics solve uses it as its prior, and what that
// frame's measurements say about the intrinsics (pose marginalised out) is added to it. The
// information gathered from the images fades with a memory of `memory_frames` (so a slow change,
// e.g. focus, is followed); the base prior around the calibration never fades, so a direction
// the images do not constrain cannot drift:
//   Lambda_k = Lambda_0 + (1 - 1/memory) (Lambda_{k-1} - Lambda_0) + I_k,
//   mean_k   = the frame's MAP estimate (which combined mean_{k-1}, Lambda_{k-1} and the frame).

#include <Eigen/Core>
#include <vigor/geometry/camera_model.hpp>
#include <vigor/edge_tracker/intrinsics_prior_term.hpp>

namespace vigor::edge_tracker {

struct IntrinsicsFilterConfig {
  double prior_px = 5.0;         // std of each of fx, fy, cx, cy around the calibration (px)
  double memory_frames = 100.0;  // frames over which the images' information fades (>= 1)
};

class IntrinsicsFilter {
 public:
  IntrinsicsFilter(const geometry::CameraIntrinsics& calibration, IntrinsicsFilterConfig config);

  // The prior for the next frame's solve.
  const IntrinsicsPrior& prior() const { return prior_; }
  // After a trusted frame: its MAP intrinsics and its own information on them.
  void update(const geometry::CameraIntrinsics& estimate, const Eigen::Matrix4d& information);
  // The current estimate: the calibration with fx, fy, cx, cy replaced.
  geometry::CameraIntrinsics intrinsics() const;
  // Standard deviations of fx, fy, cx, cy (px).
  Eigen::Vector4d standard_deviations() const;

 private:
  geometry::CameraIntrinsics calibration_;
  IntrinsicsFilterConfig config_;
  Eigen::Matrix4d base_information_;
  IntrinsicsPrior prior_;
};

}  // namespace vigor::edge_tracker
