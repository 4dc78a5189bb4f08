// Tracker experiments of issue 3 on rendered images of the mock-up (ground truth known here
// only):
//   tracker_jitter    still scene at 0.30 m, sigma 2 noise, 100 frames (paper §2.5.1)
//   tracker_sequence  moving camera, noise, clutter, 20 % occlusion in the middle of the run
#include <spdlog/spdlog.h>

#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vigor/edge_tracker/bsp_visibility.hpp>
#include <vigor/edge_tracker/edge_tracker.hpp>
#include <vigor/geometry/se3.hpp>
#include <vigor/scene/model.hpp>
#include <vigor/scene/renderer.hpp>

#include "experiment_registry.hpp"
#include "scenes.hpp"

using namespace vigor;
using experiments::ExperimentOptions;
using experiments::pose_error;
using experiments::PoseError;
using nlohmann::json;

namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kStartMm = 5.0, kStartDeg = 2.0;  // issue 3: start at least 5 mm / 2 deg off

json tracker_jitter(const ExperimentOptions& options) {
  const int frames = options.frames > 0 ? options.frames : 100;
  const int skip = 10;  // convergence from the start offset: done after 3-5 frames
  if (frames <= skip + 1) throw std::runtime_error("--frames: tracker_jitter needs more than 11");
  const scene::Model model =
      scene::load_model(experiments::source_path("deploy/models/ship_part.obj"));
  const geometry::CameraModel camera{geometry::CameraIntrinsics{}};  // 640x480, f 800
  // 0.30 m from an aim point on the plate, oblique (square-on is nearly degenerate in depth). At
  // 0.30 m the whole part does not fit in the view; aimed at its centre, both ends of the
  // stiffeners leave the image and translation along them becomes unobservable (a 3 mm bias
  // from the start offset). Aimed 6 cm towards +x, the +x end stays in view.
  const Eigen::Vector3d target(0.06, 0, 0.01);
  const Eigen::Vector3d eye = target + 0.30 * Eigen::Vector3d(0.45, -0.62, 0.65).normalized();
  const Eigen::Isometry3d truth = experiments::look_at(eye, target);
  scene::RenderOptions render;
  render.noise_sigma = 2.0;
  scene::SceneRenderer renderer(model, camera, render);
  edge_tracker::EdgeTracker tracker(std::make_shared<edge_tracker::BspVisibility>(model), camera);
  tracker.initialise(experiments::offset_pose(truth, kStartMm, kStartDeg));

  std::vector<Eigen::Isometry3d> poses;
  int lost = 0, nodes = 0;
  for (int i = 0; i < frames; ++i) {
    const edge_tracker::TrackResult r = tracker.track(renderer.render(truth).image);
    if (r.status == edge_tracker::TrackStatus::kLost) ++lost;
    if (i >= skip) {
      poses.push_back(r.camera_from_object);
      nodes += r.nodes_sampled;
    }
  }
  // Spread about the mean pose (§2.5.1 r.m.s.): translation about the mean translation, rotation
  // as the rotation vectors about their mean, taken relative to the first converged pose.
  const double n = static_cast<double>(poses.size());
  Eigen::Vector3d mean_t = Eigen::Vector3d::Zero(), mean_w = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d reference = poses.front().linear();
  for (const auto& p : poses) {
    mean_t += p.translation() / n;
    mean_w += geometry::so3_log(p.linear() * reference.transpose()) / n;
  }
  double ss_t = 0, ss_w = 0;
  for (const auto& p : poses) {
    ss_t += (p.translation() - mean_t).squaredNorm();
    ss_w += (geometry::so3_log(p.linear() * reference.transpose()) - mean_w).squaredNorm();
  }
  Eigen::Isometry3d mean_pose = Eigen::Isometry3d::Identity();
  mean_pose.linear() = geometry::so3_exp(mean_w) * reference;
  mean_pose.translation() = mean_t;
  const PoseError bias = pose_error(mean_pose, truth);
  return {{"experiment", "tracker_jitter"},
          {"frames", frames},
          {"frames_after_convergence", poses.size()},
          {"distance_m", 0.30},
          {"aim_point_m", {target.x(), target.y(), target.z()}},
          {"noise_sigma", render.noise_sigma},
          {"mean_nodes", nodes / n},
          {"lost", lost},
          {"rms_translation_mm", 1e3 * std::sqrt(ss_t / n)},
          {"rms_rotation_deg", std::sqrt(ss_w / n) / kDeg},
          {"bias_translation_mm", bias.mm},
          {"bias_rotation_deg", bias.deg}};
}

json tracker_sequence(const ExperimentOptions& options) {
  experiments::TrajectorySpec spec;
  if (options.frames > 0) spec.frames = options.frames;
  const experiments::Trajectory path = experiments::make_trajectory(spec);
  const scene::Model model =
      scene::load_model(experiments::source_path("deploy/models/ship_part.obj"));
  const geometry::CameraModel camera{geometry::CameraIntrinsics{}};
  scene::RenderOptions clear;  // noise sigma 2, textured table clutter (the defaults)
  clear.noise_sigma = 2.0;
  clear.background.textured = true;
  scene::RenderOptions occluded = clear;
  occluded.occlusion.fraction = 0.20;
  // Occluded over the middle fifth of the run.
  const int occlusion_from = spec.frames * 2 / 5, occlusion_to = spec.frames * 3 / 5;
  scene::SceneRenderer renderer(model, camera, clear);
  scene::SceneRenderer occluding_renderer(model, camera, occluded);

  edge_tracker::EdgeTracker tracker(std::make_shared<edge_tracker::BspVisibility>(model), camera);
  tracker.initialise(
      experiments::offset_pose(path.camera_from_object.front(), kStartMm, kStartDeg));
  const int warm_up = tracker.config().frames_to_confirm;  // INITIALISING by design

  int tracking = 0, lost = 0, success = 0, false_good = 0;
  double sum_mm = 0, max_mm = 0, sum_deg = 0, max_deg = 0, tracking_seconds = 0;
  int max_mm_frame = -1;
  std::string first_lost_reason;
  for (int i = 0; i < spec.frames; ++i) {
    const Eigen::Isometry3d& truth = path.camera_from_object[i];
    const bool occlude = i >= occlusion_from && i < occlusion_to;
    const cv::Mat image = (occlude ? occluding_renderer : renderer).render(truth).image;
    const auto t0 = std::chrono::steady_clock::now();
    const edge_tracker::TrackResult r = tracker.track(image);
    tracking_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const PoseError e = pose_error(r.camera_from_object, truth);
    if (r.status == edge_tracker::TrackStatus::kLost) {
      ++lost;
      if (first_lost_reason.empty())
        first_lost_reason = "frame " + std::to_string(i) + ": " + r.reason;
    }
    if (r.status != edge_tracker::TrackStatus::kTracking) continue;
    ++tracking;
    const bool good = e.mm <= 2.0 && e.deg <= 1.0;
    if (!good) ++false_good;
    if (good && i >= warm_up) ++success;
    sum_mm += e.mm;
    sum_deg += e.deg;
    if (e.mm > max_mm) max_mm_frame = i;
    max_mm = std::max(max_mm, e.mm);
    max_deg = std::max(max_deg, e.deg);
  }
  const double counted = std::max(1, tracking);
  return {{"experiment", "tracker_sequence"},
          {"frames", spec.frames},
          {"rate_hz", spec.rate_hz},
          {"distance_m", {path.min_distance, path.max_distance}},
          {"peak_speed_m_s", path.peak_speed},
          {"peak_rate_deg_s", path.peak_rate_deg},
          {"occluded_frames", {occlusion_from, occlusion_to}},
          {"occlusion_fraction", occluded.occlusion.fraction},
          {"success_rate", static_cast<double>(success) / std::max(1, spec.frames - warm_up)},
          {"tracking_frames", tracking},
          {"lost_frames", lost},
          {"mean_translation_mm", sum_mm / counted},
          {"max_translation_mm", max_mm},
          {"max_translation_frame", max_mm_frame},
          {"mean_rotation_deg", sum_deg / counted},
          {"max_rotation_deg", max_deg},
          {"ms_per_frame", 1e3 * tracking_seconds / spec.frames},
          {"false_good", false_good},
          {"first_lost", first_lost_reason}};
}

const experiments::Registration jitter_registration{
    "tracker_jitter",
    {"still scene at 0.30 m, sigma 2 noise, 100 frames (paper §2.5.1)", tracker_jitter}};
const experiments::Registration sequence_registration{
    "tracker_sequence",
    {"moving camera, noise, clutter, 20 % occlusion in the middle of the run", tracker_sequence}};

}  // namespace
