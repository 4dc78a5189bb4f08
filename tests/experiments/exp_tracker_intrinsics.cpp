// Tracker experiment of issue 3 on rendered images of the mock-up (ground truth known here only):
//   tracker_intrinsics  moving camera; the tracker's calibration has the focal length 5 % and the
//                       principal point 10 px off; on-line intrinsics estimation (§2.6) on.
// The same sequence is tracked a second time with the estimation off, for comparison.
#include <spdlog/spdlog.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vigor/edge_tracker/bsp_visibility.hpp>
#include <vigor/edge_tracker/edge_tracker.hpp>
#include <vigor/scene/model.hpp>
#include <vigor/scene/renderer.hpp>

#include "experiment_registry.hpp"
#include "scenes.hpp"

using namespace vigor;
using experiments::ExperimentOptions;
using nlohmann::json;

namespace {

constexpr double kStartMm = 5.0, kStartDeg = 2.0;  // issue 3: start at least 5 mm / 2 deg off
constexpr double kFocalOff = 0.05;                 // 5 % longer than the truth
const Eigen::Vector2d kPrincipalOff(8.0, -6.0);    // 10 px

struct IntrinsicsError {
  double focal_percent = 0;  // the worse of fx, fy
  double principal_px = 0;   // |(cx, cy) - truth|
};

IntrinsicsError intrinsics_error(const geometry::CameraIntrinsics& k,
                                 const geometry::CameraIntrinsics& truth) {
  return {
      100 * std::max(std::abs(k.fx - truth.fx) / truth.fx, std::abs(k.fy - truth.fy) / truth.fy),
      std::hypot(k.cx - truth.cx, k.cy - truth.cy)};
}

struct Run {
  json checkpoints = json::array();
  geometry::CameraIntrinsics final_intrinsics;
  Eigen::Vector4d final_std = Eigen::Vector4d::Zero();
  int tracking = 0, lost = 0, false_good = 0;
  double sum_mm = 0, sum_deg = 0, max_mm = 0, last_mm = 0, last_deg = 0;
  std::string first_lost;
};

Run track_sequence(const scene::Model& model, const experiments::Trajectory& path,
                   scene::SceneRenderer& renderer, const geometry::CameraIntrinsics& truth_k,
                   const geometry::CameraIntrinsics& start_k, bool estimate) {
  edge_tracker::EdgeTrackerConfig config;
  config.solver.estimate_intrinsics = estimate;
  // The calibration is believed to within ~6 % (50 px on f = 800): the prior must admit the
  // 5 % error, and the images' information soon outweighs it.
  config.solver.intrinsics_prior_px = 50;
  edge_tracker::EdgeTracker tracker(std::make_shared<edge_tracker::BspVisibility>(model),
                                    geometry::CameraModel(start_k), config);
  tracker.initialise(
      experiments::offset_pose(path.camera_from_object.front(), kStartMm, kStartDeg));
  renderer.reset_noise(1);
  Run run;
  const int frames = static_cast<int>(path.camera_from_object.size());
  for (int i = 0; i < frames; ++i) {
    const Eigen::Isometry3d& truth = path.camera_from_object[i];
    const edge_tracker::TrackResult r = tracker.track(renderer.render(truth).image);
    const experiments::PoseError e = experiments::pose_error(r.camera_from_object, truth);
    if (r.status == edge_tracker::TrackStatus::kLost) {
      ++run.lost;
      if (run.first_lost.empty()) run.first_lost = "frame " + std::to_string(i) + ": " + r.reason;
    }
    if (r.status == edge_tracker::TrackStatus::kTracking) {
      ++run.tracking;
      run.sum_mm += e.mm;
      run.sum_deg += e.deg;
      run.max_mm = std::max(run.max_mm, e.mm);
      if (e.mm > 2.0 || e.deg > 1.0) ++run.false_good;
    }
    const bool checkpoint = (i + 1) % 50 == 0 || i + 1 == frames || i < 3;
    if (estimate && checkpoint) {
      const IntrinsicsError k = intrinsics_error(r.intrinsics, truth_k);
      run.checkpoints.push_back({{"frame", i + 1},
                                 {"focal_error_percent", k.focal_percent},
                                 {"principal_point_error_px", k.principal_px},
                                 {"translation_error_mm", e.mm}});
    }
    run.final_intrinsics = r.intrinsics;
    run.final_std = r.intrinsics_std_px;
    run.last_mm = e.mm;
    run.last_deg = e.deg;
  }
  return run;
}

json pose_summary(const Run& run) {
  const double counted = std::max(1, run.tracking);
  return {{"tracking_frames", run.tracking},    {"lost_frames", run.lost},
          {"false_good", run.false_good},       {"mean_translation_mm", run.sum_mm / counted},
          {"max_translation_mm", run.max_mm},   {"mean_rotation_deg", run.sum_deg / counted},
          {"last_translation_mm", run.last_mm}, {"last_rotation_deg", run.last_deg},
          {"first_lost", run.first_lost}};
}

json tracker_intrinsics(const ExperimentOptions& options) {
  // The run without estimation loses track often; its warnings would interleave with the JSON.
  const spdlog::level::level_enum level = spdlog::get_level();
  spdlog::set_level(spdlog::level::err);
  experiments::TrajectorySpec spec;
  if (options.frames > 0) spec.frames = options.frames;
  const experiments::Trajectory path = experiments::make_trajectory(spec);
  const scene::Model model =
      scene::load_model(experiments::source_path("deploy/models/ship_part.obj"));
  const geometry::CameraIntrinsics truth_k;  // 640x480, f 800, (319.5, 239.5)
  geometry::CameraIntrinsics start_k = truth_k;
  start_k.fx *= 1 + kFocalOff;
  start_k.fy *= 1 + kFocalOff;
  start_k.cx += kPrincipalOff.x();
  start_k.cy += kPrincipalOff.y();
  scene::RenderOptions render;  // noise sigma 2, textured table clutter
  render.noise_sigma = 2.0;
  render.background.textured = true;
  scene::SceneRenderer renderer(model, geometry::CameraModel(truth_k), render);

  const Run on = track_sequence(model, path, renderer, truth_k, start_k, true);
  const Run off = track_sequence(model, path, renderer, truth_k, start_k, false);
  spdlog::set_level(level);
  const IntrinsicsError start = intrinsics_error(start_k, truth_k);
  const IntrinsicsError end = intrinsics_error(on.final_intrinsics, truth_k);
  const auto& k = on.final_intrinsics;
  return {{"experiment", "tracker_intrinsics"},
          {"frames", spec.frames},
          {"distance_m", {path.min_distance, path.max_distance}},
          {"peak_speed_m_s", path.peak_speed},
          {"peak_rate_deg_s", path.peak_rate_deg},
          {"noise_sigma", render.noise_sigma},
          {"start_focal_error_percent", start.focal_percent},
          {"start_principal_point_error_px", start.principal_px},
          {"focal_error_percent", end.focal_percent},
          {"principal_point_error_px", end.principal_px},
          {"final_intrinsics", {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}}},
          {"final_std_px",
           {{"fx", on.final_std(0)},
            {"fy", on.final_std(1)},
            {"cx", on.final_std(2)},
            {"cy", on.final_std(3)}}},
          {"checkpoints", on.checkpoints},
          {"with_estimation", pose_summary(on)},
          {"without_estimation", pose_summary(off)}};
}

const experiments::Registration intrinsics_registration{
    "tracker_intrinsics",
    {"moving camera, focal length 5 % and principal point 10 px off, on-line intrinsics (§2.6)",
     tracker_intrinsics}};

}  // namespace
