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
// Status: INITIALISING after (re)initialisation until `frames_to_confirm` consecutive frames pass
// the verification (PoseVerifier: contour explained, gradient agreement, stability), then
// TRACKING; any failed per-frame check (TrackQuality) gives LOST with a reason. While
// INITIALISING the search is wide and, on the first frame after each (re)start, several start
// hypotheses are fitted and the one that explains most of the contour is kept. After LOST the
// next frame restarts from the last good pose (or the pose given to initialise()), carried to
// the image's time by the motion source when there is one. The returned pose is always a finite
// rigid transform; only TRACKING poses are fit to servo on.

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>
#include <vigor/edge_tracker/edge_search.hpp>
#include <vigor/edge_tracker/initialiser.hpp>
#include <vigor/edge_tracker/intrinsics_filter.hpp>
#include <vigor/edge_tracker/model_segment.hpp>
#include <vigor/edge_tracker/motion_predictor.hpp>
#include <vigor/edge_tracker/node_sampler.hpp>
#include <vigor/edge_tracker/polarity_memory.hpp>
#include <vigor/edge_tracker/pose_solver.hpp>
#include <vigor/edge_tracker/pose_verification.hpp>
#include <vigor/edge_tracker/track_quality.hpp>
#include <vigor/geometry/camera_model.hpp>
#include <vigor/geometry/se3.hpp>

namespace vigor::edge_tracker {

enum class TrackStatus { kTracking, kLost, kInitialising };
const char* to_string(TrackStatus status);

// Where a frame's search started: the previous pose, the constant-velocity extrapolation, or the
// camera motion reported by the motion source (the robot's joints).
enum class Prediction { kNone, kConstantVelocity, kMotionSource };
const char* to_string(Prediction prediction);

// camera(to)_from_camera(from) between two image times (ns), nullopt when unknown (e.g.
// JointMotion::camera_motion of the eye-in-hand robot).
using MotionSource =
    std::function<std::optional<Eigen::Isometry3d>(int64_t from_ns, int64_t to_ns)>;

// How INITIALISING frames search. The start given to initialise(), or the last good pose after
// LOST, may be off by more than a frame's motion: the first frame after each (re)start searches
// its first pass over +-range_px and tries `hypotheses` starts: the start itself, then moved in
// the image by +-range_px along x and along y, then turned by +-roll_deg about the line of sight
// through the visible model; every INITIALISING frame gets `passes` passes.
struct InitialisationConfig {
  int range_px = 24;
  int passes = 4;
  int hypotheses = 7;  // 1..7, in the order above
  double roll_deg = 10;
};

struct EdgeTrackerConfig {
  NodeSamplerConfig sampling;
  EdgeSearchConfig search;
  PoseSolverConfig solver;
  QualityConfig quality;
  PolarityConfig polarity;
  InitialisationConfig initialisation;
  VerificationConfig verification;
  int passes_per_frame = 2;  // (a)-(e) again from the improved pose: new nodes, new search
  // Search range of the passes after a pass that converged (px; 0: search.range_px). That pass
  // has brought the model to within about a pixel of the image edges, so a narrower search finds
  // the same edges, with less clutter and less work.
  int refine_range_px = 5;
  // Passes after the first sample the edges found visible at the frame's start pose: a pass moves
  // the pose by a fraction of a millimetre, which moves an occlusion boundary by less than a node
  // spacing, and the robust fit absorbs a node or two near it.
  bool visibility_once_per_frame = true;
  // Consecutive verified frames before INITIALISING becomes TRACKING (at least 2: the stability
  // test needs a previous frame).
  int frames_to_confirm = 3;
  bool recover_from_last_good = true;
  // With the images' time stamps (track(gray, stamp)): each search starts from the pose carried
  // to the image's time by the motion source (set_motion_source) or, without one, extrapolated
  // at constant velocity (MotionPredictor), at most this many frames ahead.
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
  int iterations = 0;  // Gauss-Newton updates over all passes
  std::string reason;  // why LOST, or why still INITIALISING (empty when TRACKING)
  Prediction prediction = Prediction::kNone;
  double spacing_px = 0;  // node spacing used (follows the object's size in the image)
  // INITIALISING frames: the verification of the pose (TRACKING frames: default, not evaluated).
  Verification verification;
  // INITIALISING frames: which start hypothesis was kept (0: the start; 1, 2: shifted +x, -x;
  // 3, 4: +y, -y; 5, 6: turned + and - about the line of sight; logged when not 0)
  int hypothesis = 0;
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
  // The camera's own motion between image times (eye-in-hand: from the robot's joints); it takes
  // precedence over the constant-velocity prediction. Called from track() only.
  void set_motion_source(MotionSource source) { motion_source_ = std::move(source); }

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
               const geometry::CameraModel& camera, const NodeSampler& sampler,
               const EdgeSearch& search, bool new_visibility);

  struct FrameFit {
    PoseSolution solution;
    int iterations = 0;
    double spacing_px = 0;
  };
  // measure + solve, `passes` times from `start` (`from_afar`: the first pass with the wide
  // search and every node); `camera` follows on-line intrinsics when estimated.
  FrameFit fit(const cv::Mat& gray, const Eigen::Isometry3d& start, geometry::CameraModel& camera,
               const PoseSolver& solver, bool from_afar, int passes, bool estimate_intrinsics);
  Prediction predict(std::optional<int64_t> stamp_ns);
  TrackResult tracking_frame(const cv::Mat& gray, const Eigen::Isometry3d& frame_start);
  TrackResult initialising_frame(const cv::Mat& gray, const Eigen::Isometry3d& frame_start,
                                 Prediction prediction, std::optional<int64_t> stamp_ns);
  std::vector<Eigen::Isometry3d> start_hypotheses(const Eigen::Isometry3d& start) const;

  void restart(const Eigen::Isometry3d& pose, std::optional<int64_t> stamp_ns);
  void learn_polarity(const std::vector<Measurement>& measurements, const PoseSolution& solution);
  TrackResult lost(std::string reason);

  std::shared_ptr<const VisibilitySource> visibility_;
  geometry::CameraModel camera_;
  EdgeTrackerConfig config_;
  NodeSampler sampler_;
  // The first pass after a (re)start, from a pose millimetres off: every node, the unresolvable
  // pairs too (they pull towards the truth from afar; dropping them slowed the first frames).
  NodeSampler initial_sampler_;
  EdgeSearch search_;
  EdgeSearch refine_search_;   // passes after the first
  EdgeSearch initial_search_;  // INITIALISING frames (initialisation.range_px)
  PoseSolver solver_;
  PoseSolver pose_only_solver_;  // while not TRACKING (or without on-line intrinsics)
  TrackQuality quality_;
  PoseVerifier verifier_;
  PolarityMemory polarity_;
  IntrinsicsFilter intrinsics_filter_;
  MotionPredictor predictor_;
  MotionSource motion_source_;

  TrackStatus status_ = TrackStatus::kLost;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  std::optional<int64_t> pose_stamp_;  // the image time pose_ belongs to, when known
  std::optional<Eigen::Isometry3d> last_good_;
  std::optional<int64_t> last_good_stamp_;
  int good_frames_ = 0;       // consecutive verified frames
  int stable_frames_ = 0;     // ... of which the stability test saw (not the first after a start)
  bool fresh_start_ = false;  // the next frame is the first since a (re)start
  std::vector<Measurement> best_measurements_;  // scratch of initialising_frame()
  std::vector<Measurement> measurements_;
  std::vector<double> weights_;
  std::vector<TrackingNode> nodes_;     // scratch of measure(), kept for its capacity
  std::vector<ModelSegment> segments_;  // visible edges, as last computed by measure()
  double last_spacing_px_ = 0;          // of measure()'s last sampling
};

}  // namespace vigor::edge_tracker
