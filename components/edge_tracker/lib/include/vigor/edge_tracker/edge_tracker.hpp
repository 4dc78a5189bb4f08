#pragma once
// The eye-in-hand model-based edge tracker (paper §2.2-2.3, Fig. 3). Each frame, from the current
// estimate of E = camera_from_object:
//   (a) visible model edges (hidden-line removal),      VisibilitySource
//   (b) nodes at regular image spacing along them,        NodeSampler
//   (c) 1-D search for the image edge along each normal,  EdgeSearch (+ learned polarity)
//   (d) robust least squares over the generators' motion, PoseSolver (eqs. 7-11)
//   (e) E <- E exp(sum alpha_i G_i)                        (eq. 12)
// repeated `passes_per_frame` times, then judged by TrackQuality.
//
// Status: INITIALISING after (re)initialisation until `frames_to_confirm` consecutive good frames,
// then TRACKING; any failed check gives LOST with a reason. After LOST the next frame restarts
// from the last good pose (or the pose given to initialise()). The returned pose is always a
// finite rigid transform; only TRACKING poses are fit to servo on.

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>
#include <vigor/geometry/camera_model.hpp>
#include <vigor/geometry/se3.hpp>
#include <vigor/edge_tracker/edge_search.hpp>
#include <vigor/edge_tracker/initialiser.hpp>
#include <vigor/edge_tracker/intrinsics_filter.hpp>
#include <vigor/edge_tracker/model_segment.hpp>
#include <vigor/edge_tracker/motion_predictor.hpp>
#include <vigor/edge_tracker/node_sampler.hpp>
#include <vigor/edge_tracker/polarity_memory.hpp>
#include <vigor/edge_tracker/pose_solver.hpp>
#include <vigor/edge_tracker/track_quality.hpp>

namespace vigor::edge_tracker {

enum class TrackStatus { kTracking, kLost, kInitialising };
const char* to_string(TrackStatus status);

struct EdgeTrackerConfig {
  NodeSamplerConfig sampling;
  EdgeSearchConfig search;
  PoseSolverConfig solver;
  QualityConfig quality;
  PolarityConfig polarity;
  int passes_per_frame = 2;  // (a)-(e) again from the improved pose: new nodes, new search
  // Search range of the passes after a pass that converged (px; 0: search.range_px). That pass
  // has brought the model to within about a pixel of the image edges, so a narrower search finds
  // the same edges, with less clutter and less work.
  int refine_range_px = 5;
  // Passes after the first sample the edges found visible at the frame's start pose: a pass moves
  // the pose by a fraction of a millimetre, which moves an occlusion boundary by less than a node
  // spacing, and the robust fit absorbs a node or two near it.
  bool visibility_once_per_frame = true;
  int frames_to_confirm = 3;  // consecutive good frames before INITIALISING becomes TRACKING
  bool recover_from_last_good = true;
  // With the images' time stamps (track(gray, stamp)): each search starts from the pose
  // extrapolated at the image's time (MotionPredictor), at most this many frames ahead.
  bool predict_motion = true;
  double prediction_max_frames_ahead = 5;
  // With solver.estimate_intrinsics: the estimate is carried over the frames (IntrinsicsFilter),
  // around the calibration with std solver.intrinsics_prior_px, the images' information fading
  // over this many frames.
  double intrinsics_memory_frames = 100;
};

struct TrackResult {
  TrackStatus status = TrackStatus::kLost;
  Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();
  // Of the object-frame twist delta, E_true = E exp(delta) (m, rad; translation first). For a
  // camera-frame twist use Ad_E cov Ad_E^T. Large (1e6 I) when LOST.
  geometry::Matrix6d covariance = 1e6 * geometry::Matrix6d::Identity();
  int nodes_sampled = 0;
  int nodes_matched = 0;   // inliers of the robust fit
  double residual_px = 0;  // weighted RMS of the normal distances
  double quality = 0;      // score in [0, 1]
  double mean_projection_angle_deg = 90;
  int iterations = 0;                     // Gauss-Newton updates over all passes
  std::string reason;                     // why LOST (empty otherwise)
  geometry::CameraIntrinsics intrinsics;  // the (possibly on-line estimated) intrinsics used
  // With on-line intrinsics: std of the estimate of fx, fy, cx, cy (px); zero otherwise.
  Eigen::Vector4d intrinsics_std_px = Eigen::Vector4d::Zero();
};

class EdgeTracker {
 public:
  EdgeTracker(std::shared_ptr<const VisibilitySource> visibility, geometry::CameraModel camera,
              EdgeTrackerConfig config = {});

  // From a known (e.g. taught) pose. Throws std::invalid_argument if it is not a finite rigid pose.
  void initialise(const Eigen::Isometry3d& camera_from_object);
  // From >= 4 2-D/3-D correspondences; on failure the tracker is unchanged.
  PnpResult initialise_from_correspondences(const std::vector<Eigen::Vector2d>& pixels,
                                            const std::vector<Eigen::Vector3d>& points_object);
  // Restart from the last good pose; false if there is none.
  bool reinitialise_from_last_good();

  // `stamp_ns`: when the image was taken (its header stamp); with it the search starts from the
  // pose predicted at that time (config.predict_motion), without it from the last pose.
  TrackResult track(const cv::Mat& gray, std::optional<int64_t> stamp_ns = std::nullopt);

  TrackStatus status() const { return status_; }
  bool initialised() const { return last_good_.has_value(); }
  const Eigen::Isometry3d& pose() const { return pose_; }
  const geometry::CameraModel& camera() const { return camera_; }
  const EdgeTrackerConfig& config() const { return config_; }
  // The last frame's measurements and their robust weights (for display and tests).
  const std::vector<Measurement>& last_measurements() const { return measurements_; }
  const std::vector<double>& last_weights() const { return weights_; }
  const PolarityMemory& polarity() const { return polarity_; }
  const IntrinsicsFilter& intrinsics_filter() const { return intrinsics_filter_; }

 private:
  std::optional<std::string> image_problem(const cv::Mat& gray) const;
  // Fills measurements_: nodes on the visible edges at `pose`, and the 1-D search at each.
  // `segments_` is recomputed at `pose` first if `new_visibility`.
  void measure(const cv::Mat& gray, const Eigen::Isometry3d& pose,
               const geometry::CameraModel& camera, const EdgeSearch& search, bool new_visibility);

  void restart(const Eigen::Isometry3d& pose);
  void learn_polarity(const std::vector<Measurement>& measurements, const PoseSolution& solution);
  TrackResult lost(std::string reason);

  std::shared_ptr<const VisibilitySource> visibility_;
  geometry::CameraModel camera_;
  EdgeTrackerConfig config_;
  NodeSampler sampler_;
  // While INITIALISING, from a pose millimetres off: every node, the unresolvable pairs too
  // (they pull towards the truth from afar; dropping them slowed the first frames).
  NodeSampler initial_sampler_;
  EdgeSearch search_;
  EdgeSearch refine_search_;  // passes after the first
  PoseSolver solver_;
  PoseSolver pose_only_solver_;  // while not TRACKING (or without on-line intrinsics)
  TrackQuality quality_;
  PolarityMemory polarity_;
  IntrinsicsFilter intrinsics_filter_;
  MotionPredictor predictor_;

  TrackStatus status_ = TrackStatus::kLost;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> last_good_;
  int good_frames_ = 0;
  std::vector<Measurement> measurements_;
  std::vector<double> weights_;
  std::vector<TrackingNode> nodes_;     // scratch of measure(), kept for its capacity
  std::vector<ModelSegment> segments_;  // visible edges, as last computed by measure()
};

}  // namespace vigor::edge_tracker
