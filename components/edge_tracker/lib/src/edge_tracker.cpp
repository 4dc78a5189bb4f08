#include "vigor/edge_tracker/edge_tracker.hpp"

#include <spdlog/spdlog.h>

#include <map>
#include <numbers>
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

// Quality limits whose node floors the verification's defaults must not contradict.
VerificationConfig with_inlier_weight(VerificationConfig verification, const QualityConfig& q) {
  verification.inlier_weight = q.inlier_weight;
  verification.min_gradient = q.min_gradient;
  return verification;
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

const char* to_string(Prediction prediction) {
  switch (prediction) {
    case Prediction::kConstantVelocity:
      return "constant_velocity";
    case Prediction::kMotionSource:
      return "motion_source";
    case Prediction::kNone:
      break;
  }
  return "none";
}

EdgeTracker::EdgeTracker(std::shared_ptr<const VisibilitySource> visibility,
                         geometry::CameraModel camera, EdgeTrackerConfig config)
    : visibility_(std::move(visibility)),
      camera_(std::move(camera)),
      config_(config),
      sampler_(with_room_for_search(config.sampling, config.search)),
      // The border margin of the tracking search, not of the wide one: nodes near the border
      // matter (without them the cell's view converged 0.3 deg off, then drifted back once
      // TRACKING); a wide search line leaving the image reads the replicated border, no edge.
      initial_sampler_(keeping_close_pairs(with_room_for_search(config.sampling, config.search))),
      search_(config.search),
      refine_search_(with_range(config.search, config.refine_range_px)),
      initial_search_(with_range(config.search, config.initialisation.range_px)),
      solver_(with_prior_mean(config.solver, camera_.intrinsics())),
      pose_only_solver_(without_intrinsics(config.solver)),
      quality_(config.quality),
      verifier_(with_inlier_weight(config.verification, config.quality)),
      polarity_(config.polarity),
      intrinsics_filter_(camera_.intrinsics(),
                         {config.solver.intrinsics_prior_px, config.intrinsics_memory_frames}) {
  if (!visibility_) throw std::invalid_argument("EdgeTracker: no visibility source");
  if (config_.passes_per_frame < 1 || config_.frames_to_confirm < 1) {
    throw std::invalid_argument("EdgeTracker: passes_per_frame and frames_to_confirm >= 1");
  }
  const InitialisationConfig& init = config_.initialisation;
  if (init.range_px < 1 || init.passes < 1 || init.hypotheses < 1 || init.hypotheses > 7 ||
      !(init.roll_deg >= 0 && init.roll_deg < 90)) {
    throw std::invalid_argument(
        "EdgeTracker: initialisation range_px, passes >= 1, hypotheses 1..7, 0 <= roll_deg < 90");
  }
}

void EdgeTracker::initialise(const Eigen::Isometry3d& camera_from_object) {
  if (!geometry::is_finite(camera_from_object)) {
    throw std::invalid_argument("EdgeTracker::initialise: pose is not a finite rigid transform");
  }
  last_good_ = camera_from_object;
  last_good_stamp_.reset();  // a pose given for "now", whatever the next image's time
  restart(camera_from_object, std::nullopt);
}

PnpResult EdgeTracker::initialise_from_correspondences(
    const std::vector<Eigen::Vector2d>& pixels, const std::vector<Eigen::Vector3d>& points_object) {
  PnpResult pnp = pose_from_correspondences(pixels, points_object, camera_);
  if (pnp.ok) initialise(pnp.camera_from_object);
  return pnp;
}

bool EdgeTracker::reinitialise_from_last_good() {
  if (!last_good_) return false;
  restart(*last_good_, last_good_stamp_);
  return true;
}

void EdgeTracker::restart(const Eigen::Isometry3d& pose, std::optional<int64_t> stamp_ns) {
  pose_ = pose;
  pose_stamp_ = stamp_ns;
  status_ = TrackStatus::kInitialising;
  good_frames_ = 0;
  stable_frames_ = 0;
  fresh_start_ = true;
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
                          const geometry::CameraModel& camera, const NodeSampler& sampler,
                          const EdgeSearch& search, bool new_visibility) {
  if (new_visibility) segments_ = visibility_->visible_segments(pose, camera);
  last_spacing_px_ = sampler.sample_into(segments_, pose, camera, nodes_);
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
  if (last_good_) {
    pose_ = *last_good_;
    pose_stamp_ = last_good_stamp_;
  }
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

Prediction EdgeTracker::predict(std::optional<int64_t> stamp_ns) {
  if (!stamp_ns || !config_.predict_motion) return Prediction::kNone;
  if (motion_source_ && pose_stamp_) {
    if (const auto motion = motion_source_(*pose_stamp_, *stamp_ns)) {
      if (geometry::is_finite(*motion)) {
        pose_ = *motion * pose_;
        return Prediction::kMotionSource;
      }
    }
  }
  if (!predictor_.can_predict(*stamp_ns)) return Prediction::kNone;
  pose_ = predictor_.predict(pose_, *stamp_ns);
  return Prediction::kConstantVelocity;
}

EdgeTracker::FrameFit EdgeTracker::fit(const cv::Mat& gray, const Eigen::Isometry3d& start,
                                       geometry::CameraModel& camera, const PoseSolver& solver,
                                       bool from_afar, int passes, bool estimate_intrinsics) {
  FrameFit f;
  for (int pass = 0; pass < passes; ++pass) {
    const Eigen::Isometry3d from = pass == 0 ? start : f.solution.camera_from_object;
    // From afar (the first pass after a start): the wide search, and every node, the
    // unresolvable pairs too: they pull towards the truth from a pose millimetres off. Once
    // near, both bias the fit (a wide search finds other edges: 0.34 deg of drift after
    // TRACKING in the cell; the pairs lock on each other's edge: 2.5 mm on ViSP's castle). The
    // narrow search only after a pass that converged (else the model may still be off).
    const bool afar = from_afar && pass == 0;
    const EdgeSearch& search =
        afar ? initial_search_ : (pass > 0 && f.solution.converged ? refine_search_ : search_);
    measure(gray, from, camera, afar ? initial_sampler_ : sampler_, search,
            pass == 0 || !config_.visibility_once_per_frame);
    if (pass == 0) f.spacing_px = last_spacing_px_;
    // The prior is the estimate before this image in every pass: the image counts once.
    f.solution = solver.solve(measurements_, from, camera,
                              estimate_intrinsics ? &intrinsics_filter_.prior() : nullptr);
    f.iterations += f.solution.iterations;
    if (!f.solution.valid) break;
    if (estimate_intrinsics) camera = geometry::CameraModel(f.solution.intrinsics);
  }
  return f;
}

std::vector<Eigen::Isometry3d> EdgeTracker::start_hypotheses(const Eigen::Isometry3d& start) const {
  std::vector<Eigen::Isometry3d> starts{start};
  const int wanted = config_.initialisation.hypotheses;
  if (wanted == 1) return starts;
  // The visible model's centre, camera frame: shifts are made at its depth, turns about it.
  const auto segments = visibility_->visible_segments(start, camera_);
  if (segments.empty()) return starts;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const ModelSegment& s : segments) centre += 0.5 * (s.start + s.end);
  centre = start * (centre / static_cast<double>(segments.size()));
  if (!(centre.z() > 0)) return starts;
  const auto& k = camera_.intrinsics();
  const double range = config_.initialisation.range_px;
  const Eigen::Vector3d shift_x(range * centre.z() / k.fx, 0, 0);
  const Eigen::Vector3d shift_y(0, range * centre.z() / k.fy, 0);
  const double roll = config_.initialisation.roll_deg * std::numbers::pi / 180;
  auto turned = [&](double angle) {
    const Eigen::Isometry3d about_centre = Eigen::Translation3d(centre) *
                                           Eigen::AngleAxisd(angle, centre.normalized()) *
                                           Eigen::Translation3d(-centre);
    return about_centre * start;
  };
  const std::vector<Eigen::Isometry3d> others{Eigen::Translation3d(shift_x) * start,
                                              Eigen::Translation3d(-shift_x) * start,
                                              Eigen::Translation3d(shift_y) * start,
                                              Eigen::Translation3d(-shift_y) * start,
                                              turned(roll),
                                              turned(-roll)};
  for (int i = 0; i + 1 < wanted && i < static_cast<int>(others.size()); ++i) {
    starts.push_back(others[i]);
  }
  return starts;
}

TrackResult EdgeTracker::initialising_frame(const cv::Mat& gray,
                                            const Eigen::Isometry3d& frame_start,
                                            Prediction prediction,
                                            std::optional<int64_t> stamp_ns) {
  const bool fresh = fresh_start_;
  fresh_start_ = false;
  const std::vector<Eigen::Isometry3d> starts =
      fresh ? start_hypotheses(frame_start) : std::vector<Eigen::Isometry3d>{frame_start};
  // Intrinsics only from a pose already confirmed: from a start several millimetres off, the
  // ten-parameter fit trades focal length against depth and can run away.
  std::optional<FrameFit> best;
  QualityReport best_quality;
  Verification best_verification;
  int best_index = 0;
  for (size_t i = 0; i < starts.size(); ++i) {
    geometry::CameraModel camera = camera_;
    FrameFit f = fit(gray, starts[i], camera, pose_only_solver_, fresh,
                     config_.initialisation.passes, false);
    const QualityReport q = quality_.assess(gray, measurements_, f.solution, starts[i], camera);
    Verification v;
    if (q.lost) {
      v.reason = q.reason;
    } else {
      v = verifier_.verify(gray, measurements_, f.solution.weights, f.solution.camera_from_object,
                           camera);
    }
    // A hypothesis must do clearly better than the start to replace it.
    constexpr double kMargin = 0.02;
    const bool better = !best || (best_quality.lost && !q.lost) ||
                        (!q.lost && v.score > best_verification.score + kMargin);
    if (better) {
      best = std::move(f);
      best_quality = q;
      best_verification = v;
      best_index = static_cast<int>(i);
      best_measurements_.swap(measurements_);
    }
  }
  measurements_.swap(best_measurements_);
  weights_ = best->solution.weights;
  if (best_index != 0) {
    // Where the start was off, for the integrator commissioning `initial_pose`.
    static constexpr const char* kMoves[] = {"",   "right",    "left",    "down",
                                             "up", "turned +", "turned -"};
    const bool turned = best_index >= 5;
    spdlog::info("edge tracker: the start fitted best moved {} {} {} in the image",
                 kMoves[best_index],
                 turned ? config_.initialisation.roll_deg : config_.initialisation.range_px,
                 turned ? "deg" : "px");
  }
  if (best_quality.lost) {
    TrackResult result = lost(best_quality.reason);
    result.nodes_sampled = best_quality.nodes;
    result.nodes_matched = best_quality.inliers;
    result.iterations = best->iterations;
    result.spacing_px = best->spacing_px;
    return result;
  }

  pose_ = best->solution.camera_from_object;
  Verification& v = best_verification;
  // Stability: where the motion so far puts the model at this frame against where the fit did.
  // That is the frame's start when it was predicted; otherwise the constant-velocity
  // extrapolation of the previous frames, even with prediction off (a camera moving at constant
  // speed is stable), and with neither stamps nor prediction the previous pose (a still scene).
  // On the first frame after a (re)start there is no motion so far: only the given start.
  if (!fresh) {
    Eigen::Isometry3d expected = frame_start;
    bool have_expectation = true;
    if (prediction == Prediction::kNone && stamp_ns) {
      have_expectation = predictor_.can_predict(*stamp_ns);
      if (have_expectation) expected = predictor_.predict(frame_start, *stamp_ns);
    }
    if (have_expectation) verifier_.check_stability(v, measurements_, pose_, expected, camera_);
  }
  learn_polarity(measurements_, best->solution);
  // The first frame after a start counts when it passes, but TRACKING needs at least one frame
  // whose stability was seen.
  good_frames_ = v.passed ? good_frames_ + 1 : 0;
  stable_frames_ = v.passed && v.jump_px ? stable_frames_ + 1 : 0;
  if (good_frames_ >= config_.frames_to_confirm && stable_frames_ >= 1) {
    status_ = TrackStatus::kTracking;
    spdlog::info(
        "edge tracker TRACKING ({} of {} nodes matched, {:.3f} px; contour {:.0f} %, "
        "gradients {:.0f} %)",
        best_quality.inliers, best_quality.nodes, best->solution.residual_rms_px,
        100 * v.contour_explained, 100 * v.gradient_agreement);
  }

  TrackResult result;
  result.status = status_;
  result.camera_from_object = pose_;
  result.covariance = best->solution.covariance;
  result.nodes_sampled = best_quality.nodes;
  result.nodes_matched = best_quality.inliers;
  result.residual_px = best->solution.residual_rms_px;
  result.quality = best_quality.score;
  result.mean_projection_angle_deg = best_quality.mean_projection_angle_deg;
  result.iterations = best->iterations;
  result.spacing_px = best->spacing_px;
  result.intrinsics = camera_.intrinsics();
  result.verification = v;
  result.hypothesis = best_index;
  if (status_ == TrackStatus::kInitialising) {
    result.reason =
        v.passed ? (v.jump_px ? "confirming" : "confirming (first frame after a start)") : v.reason;
  }
  return result;
}

TrackResult EdgeTracker::tracking_frame(const cv::Mat& gray, const Eigen::Isometry3d& frame_start) {
  geometry::CameraModel camera = camera_;
  const bool estimate_intrinsics = config_.solver.estimate_intrinsics;
  FrameFit f = fit(gray, frame_start, camera, estimate_intrinsics ? solver_ : pose_only_solver_,
                   false, config_.passes_per_frame, estimate_intrinsics);
  weights_ = f.solution.weights;

  const QualityReport q = quality_.assess(gray, measurements_, f.solution, frame_start, camera);
  if (q.lost) {
    TrackResult result = lost(q.reason);
    result.nodes_sampled = q.nodes;
    result.nodes_matched = q.inliers;
    result.iterations = f.iterations;
    result.spacing_px = f.spacing_px;
    return result;
  }

  pose_ = f.solution.camera_from_object;
  learn_polarity(measurements_, f.solution);
  // Only trusted frames teach the intrinsics (a pose still converging would bias them).
  if (estimate_intrinsics) {
    intrinsics_filter_.update(f.solution.intrinsics, f.solution.intrinsics_information);
    camera_ = geometry::CameraModel(intrinsics_filter_.intrinsics());
  }

  TrackResult result;
  result.status = status_;
  result.camera_from_object = pose_;
  result.covariance = f.solution.covariance;
  result.nodes_sampled = q.nodes;
  result.nodes_matched = q.inliers;
  result.residual_px = f.solution.residual_rms_px;
  result.quality = q.score;
  result.mean_projection_angle_deg = q.mean_projection_angle_deg;
  result.iterations = f.iterations;
  result.spacing_px = f.spacing_px;
  result.intrinsics = camera_.intrinsics();
  if (estimate_intrinsics) result.intrinsics_std_px = intrinsics_filter_.standard_deviations();
  return result;
}

TrackResult EdgeTracker::track(const cv::Mat& gray, std::optional<int64_t> stamp_ns) {
  if (const auto problem = image_problem(gray)) return lost(*problem);
  if (!last_good_) return lost("not initialised: give a pose or correspondences first");
  if (status_ == TrackStatus::kLost) {
    if (!config_.recover_from_last_good) return lost("lost; waiting for re-initialisation");
    restart(*last_good_, last_good_stamp_);
  }

  const Prediction prediction = predict(stamp_ns);
  const Eigen::Isometry3d frame_start = pose_;
  TrackResult result = status_ == TrackStatus::kInitialising
                           ? initialising_frame(gray, frame_start, prediction, stamp_ns)
                           : tracking_frame(gray, frame_start);
  result.prediction = prediction;
  if (result.status == TrackStatus::kLost) return result;
  pose_stamp_ = stamp_ns;
  if (stamp_ns) predictor_.observe(pose_, *stamp_ns);
  if (status_ == TrackStatus::kTracking) {
    last_good_ = pose_;
    last_good_stamp_ = stamp_ns;
  }
  return result;
}

}  // namespace vigor::edge_tracker
