#include "vigor/edge_tracker/edge_tracker.hpp"

#include <spdlog/spdlog.h>

#include <map>
#include <stdexcept>

namespace vigor::edge_tracker {

namespace {

// The search line (range + smoothing kernel) must stay inside the image.
NodeSamplerConfig with_room_for_search(NodeSamplerConfig sampling, const EdgeSearchConfig& s) {
  const double needed = s.range_px + 3.0 * s.smoothing_sigma_px + 2.0;
  sampling.border_margin_px = std::max(sampling.border_margin_px, needed);
  return sampling;
}

NodeSamplerConfig keeping_close_pairs(NodeSamplerConfig sampling) {
  sampling.min_edge_separation_px = 0.0;
  return sampling;
}

PoseSolverConfig without_intrinsics(PoseSolverConfig solver) {
  solver.estimate_intrinsics = false;
  return solver;
}

EdgeSearchConfig with_range(EdgeSearchConfig search, int range_px) {
  if (range_px > 0) search.range_px = range_px;
  return search;
}

// On-line intrinsics are pulled towards the calibration the tracker was built with.
PoseSolverConfig with_prior_mean(PoseSolverConfig solver, const geometry::CameraIntrinsics& k) {
  if (!solver.intrinsics_prior_mean) solver.intrinsics_prior_mean = k;
  return solver;
}

}  // namespace

const char* to_string(TrackStatus status) {
  switch (status) {
    case TrackStatus::kTracking:
      return "TRACKING";
    case TrackStatus::kInitialising:
      return "INITIALISING";
    case TrackStatus::kLost:
      break;
  }
  return "LOST";
}

EdgeTracker::EdgeTracker(std::shared_ptr<const VisibilitySource> visibility,
                         geometry::CameraModel camera, EdgeTrackerConfig config)
    : visibility_(std::move(visibility)),
      camera_(std::move(camera)),
      config_(config),
      sampler_(with_room_for_search(config.sampling, config.search)),
      initial_sampler_(keeping_close_pairs(with_room_for_search(config.sampling, config.search))),
      search_(config.search),
      refine_search_(with_range(config.search, config.refine_range_px)),
      solver_(with_prior_mean(config.solver, camera_.intrinsics())),
      pose_only_solver_(without_intrinsics(config.solver)),
      quality_(config.quality),
      polarity_(config.polarity),
      intrinsics_filter_(camera_.intrinsics(),
                         {config.solver.intrinsics_prior_px, config.intrinsics_memory_frames}) {
  if (!visibility_) throw std::invalid_argument("EdgeTracker: no visibility source");
  if (config_.passes_per_frame < 1 || config_.frames_to_confirm < 1) {
    throw std::invalid_argument("EdgeTracker: passes_per_frame and frames_to_confirm >= 1");
  }
}

void EdgeTracker::initialise(const Eigen::Isometry3d& camera_from_object) {
  if (!geometry::is_finite(camera_from_object)) {
    throw std::invalid_argument("EdgeTracker::initialise: pose is not a finite rigid transform");
  }
  last_good_ = camera_from_object;
  restart(camera_from_object);
}

PnpResult EdgeTracker::initialise_from_correspondences(
    const std::vector<Eigen::Vector2d>& pixels, const std::vector<Eigen::Vector3d>& points_object) {
  PnpResult pnp = pose_from_correspondences(pixels, points_object, camera_);
  if (pnp.ok) initialise(pnp.camera_from_object);
  return pnp;
}

bool EdgeTracker::reinitialise_from_last_good() {
  if (!last_good_) return false;
  restart(*last_good_);
  return true;
}

void EdgeTracker::restart(const Eigen::Isometry3d& pose) {
  pose_ = pose;
  status_ = TrackStatus::kInitialising;
  good_frames_ = 0;
  predictor_.reset();
  polarity_.clear();  // lighting may have changed: learn it again
}

std::optional<std::string> EdgeTracker::image_problem(const cv::Mat& gray) const {
  if (gray.empty()) return "empty image";
  if (gray.type() != CV_8UC1) {
    return "image type " + std::to_string(gray.type()) + " is not CV_8UC1 (8-bit grey)";
  }
  const auto& k = camera_.intrinsics();
  if (gray.cols != k.width || gray.rows != k.height) {
    return "image is " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
           ", the camera model expects " + std::to_string(k.width) + "x" + std::to_string(k.height);
  }
  return std::nullopt;
}

void EdgeTracker::measure(const cv::Mat& gray, const Eigen::Isometry3d& pose,
                          const geometry::CameraModel& camera, const EdgeSearch& search,
                          bool new_visibility) {
  if (new_visibility) segments_ = visibility_->visible_segments(pose, camera);
  (status_ == TrackStatus::kTracking ? sampler_ : initial_sampler_)
      .sample_into(segments_, pose, camera, nodes_);
  // Resized, not rebuilt: the hypothesis vectors keep their capacity from frame to frame.
  measurements_.resize(nodes_.size());
  for (size_t i = 0; i < nodes_.size(); ++i) {
    Measurement& m = measurements_[i];
    m.node = nodes_[i];
    search.search_into(gray, m.node.pixel, m.node.normal, polarity_.expected(m.node.edge),
                       m.hypotheses);
  }
}

TrackResult EdgeTracker::lost(std::string reason) {
  if (status_ != TrackStatus::kLost) spdlog::warn("edge tracker LOST: {}", reason);
  status_ = TrackStatus::kLost;
  predictor_.reset();
  if (last_good_) pose_ = *last_good_;
  TrackResult result;
  result.status = TrackStatus::kLost;
  result.camera_from_object = pose_;
  result.reason = std::move(reason);
  result.intrinsics = camera_.intrinsics();
  return result;
}

void EdgeTracker::learn_polarity(const std::vector<Measurement>& measurements,
                                 const PoseSolution& solution) {
  std::map<int, std::pair<int, int>> counts;  // edge -> (positive, negative)
  for (size_t i = 0; i < measurements.size(); ++i) {
    if (solution.chosen[i] < 0 || solution.weights[i] < config_.quality.inlier_weight) continue;
    auto& [positive, negative] = counts[measurements[i].node.edge];
    (measurements[i].hypotheses[solution.chosen[i]].polarity() > 0 ? positive : negative)++;
  }
  for (const auto& [edge, pn] : counts) polarity_.observe(edge, pn.first, pn.second);
}

TrackResult EdgeTracker::track(const cv::Mat& gray, std::optional<int64_t> stamp_ns) {
  if (const auto problem = image_problem(gray)) return lost(*problem);
  if (!last_good_) return lost("not initialised: give a pose or correspondences first");
  if (status_ == TrackStatus::kLost) {
    if (!config_.recover_from_last_good) return lost("lost; waiting for re-initialisation");
    restart(*last_good_);
  }

  if (stamp_ns && config_.predict_motion && status_ == TrackStatus::kTracking) {
    pose_ = predictor_.predict(pose_, *stamp_ns);
  }
  const Eigen::Isometry3d frame_start = pose_;
  geometry::CameraModel camera = camera_;
  // Intrinsics only from a pose already confirmed: from a start several millimetres off, the
  // ten-parameter fit trades focal length against depth and can run away.
  const bool estimate_intrinsics =
      config_.solver.estimate_intrinsics && status_ == TrackStatus::kTracking;
  const PoseSolver& solver = estimate_intrinsics ? solver_ : pose_only_solver_;
  PoseSolution solution;
  int iterations = 0;
  for (int pass = 0; pass < config_.passes_per_frame; ++pass) {
    const Eigen::Isometry3d start = pass == 0 ? pose_ : solution.camera_from_object;
    // The narrow search only after a pass that converged (else the model may still be off).
    measure(gray, start, camera, pass > 0 && solution.converged ? refine_search_ : search_,
            pass == 0 || !config_.visibility_once_per_frame);
    // The prior is the estimate before this image in every pass: the image counts once.
    solution = solver.solve(measurements_, start, camera,
                            estimate_intrinsics ? &intrinsics_filter_.prior() : nullptr);
    iterations += solution.iterations;
    if (!solution.valid) break;
    if (estimate_intrinsics) camera = geometry::CameraModel(solution.intrinsics);
  }
  weights_ = solution.weights;

  const QualityReport q = quality_.assess(gray, measurements_, solution, frame_start, camera);
  if (q.lost) {
    TrackResult result = lost(q.reason);
    result.nodes_sampled = q.nodes;
    result.nodes_matched = q.inliers;
    result.iterations = iterations;
    return result;
  }

  pose_ = solution.camera_from_object;
  learn_polarity(measurements_, solution);
  if (status_ == TrackStatus::kInitialising && ++good_frames_ >= config_.frames_to_confirm) {
    status_ = TrackStatus::kTracking;
    spdlog::info("edge tracker TRACKING ({} of {} nodes matched, {:.3f} px)", q.inliers, q.nodes,
                 solution.residual_rms_px);
  }
  if (status_ == TrackStatus::kTracking) {
    last_good_ = pose_;
    if (stamp_ns) predictor_.observe(pose_, *stamp_ns);
    // Only trusted frames teach the intrinsics (a pose still converging would bias them).
    if (estimate_intrinsics) {
      intrinsics_filter_.update(solution.intrinsics, solution.intrinsics_information);
      camera_ = geometry::CameraModel(intrinsics_filter_.intrinsics());
    }
  }

  TrackResult result;
  result.status = status_;
  result.camera_from_object = pose_;
  result.covariance = solution.covariance;
  result.nodes_sampled = q.nodes;
  result.nodes_matched = q.inliers;
  result.residual_px = solution.residual_rms_px;
  result.quality = q.score;
  result.mean_projection_angle_deg = q.mean_projection_angle_deg;
  result.iterations = iterations;
  result.intrinsics = camera_.intrinsics();
  if (config_.solver.estimate_intrinsics) {
    result.intrinsics_std_px = intrinsics_filter_.standard_deviations();
  }
  return result;
}

}  // namespace vigor::edge_tracker
