// tracker_speed_limit: the fastest camera the tracker follows without losing the part, with and
// without motion prediction. The camera at 0.45 m from the mock-up pans to and fro about its own
// vertical axis (the motion that moves the image most for a given angular speed): 5 still
// frames, then three periods of a 1 s sine whose peak angular speed is the speed tried, at
// 25 Hz. A speed is followed when no frame is LOST and every TRACKING pose is within 2 mm and
// 1 deg of the truth. Predictions:
//   none               each search starts at the previous pose
//   constant_velocity  the default: the last two tracked frames extrapolated (MotionPredictor)
//   joints             the camera's motion between the frames given to the tracker, as the
//                      eye-in-hand cell's JointMotion gives it from the robot's joints (here
//                      exact)
// One object per prediction: the largest speed followed, the image motion per frame at that
// speed (RMS over the model's vertices, the largest of the run), and the first speed not
// followed with its reason.
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vigor/edge_tracker/bsp_visibility.hpp>
#include <vigor/edge_tracker/edge_tracker.hpp>
#include <vigor/scene/model.hpp>
#include <vigor/scene/renderer.hpp>

#include "experiment_registry.hpp"
#include "scenes.hpp"
#include "tracker_runs.hpp"

using nlohmann::json;
using namespace vigor;
using experiments::ExperimentOptions;
using experiments::image_distance;

namespace {

constexpr double kRateHz = 25;
constexpr int kStillFrames = 5, kMovingFrames = 75;  // three periods of 1 s
constexpr double kPeriodS = 1.0;
constexpr double kGoodMm = 2.0, kGoodDeg = 1.0;

struct SpeedRun {
  bool followed = true;
  std::string failure;
  double max_image_motion_px = 0;
};

SpeedRun run(const scene::Model& model, const geometry::CameraModel& camera,
             const Eigen::Isometry3d& centre, double peak_rad_s, const std::string& prediction) {
  const double amplitude = peak_rad_s * kPeriodS / (2 * std::numbers::pi);
  std::vector<Eigen::Isometry3d> truth;
  for (int i = 0; i < kStillFrames + kMovingFrames; ++i) {
    const double t = std::max(0, i - kStillFrames) / kRateHz;
    const double pan = amplitude * std::sin(2 * std::numbers::pi * t / kPeriodS);
    // A pan of the camera by `pan` about its y axis: camera_from_object = R_y(-pan) centre.
    truth.push_back(Eigen::Isometry3d(Eigen::AngleAxisd(-pan, Eigen::Vector3d::UnitY())) * centre);
  }
  auto frame_of = [](int64_t stamp_ns) {
    return static_cast<int>(std::llround(stamp_ns * kRateHz * 1e-9));
  };
  edge_tracker::EdgeTrackerConfig config;
  config.predict_motion = prediction != "none";
  edge_tracker::EdgeTracker tracker(std::make_shared<edge_tracker::BspVisibility>(model), camera,
                                    config);
  if (prediction == "joints") {
    tracker.set_motion_source([&](int64_t from, int64_t to) -> std::optional<Eigen::Isometry3d> {
      return truth[frame_of(to)] * truth[frame_of(from)].inverse();
    });
  }
  tracker.initialise(truth.front());
  scene::SceneRenderer renderer(model, camera);
  SpeedRun r;
  for (size_t i = 0; i < truth.size(); ++i) {
    if (i > 0)
      r.max_image_motion_px =
          std::max(r.max_image_motion_px, image_distance(model, camera, truth[i], truth[i - 1]));
    const auto result = tracker.track(renderer.render(truth[i]).image,
                                      static_cast<int64_t>(std::llround(i * 1e9 / kRateHz)));
    if (!r.followed) continue;
    if (result.status == edge_tracker::TrackStatus::kLost) {
      r.followed = false;
      r.failure = "frame " + std::to_string(i) + " LOST: " + result.reason;
    } else if (result.status == edge_tracker::TrackStatus::kTracking) {
      const auto e = experiments::pose_error(result.camera_from_object, truth[i]);
      if (e.mm > kGoodMm || e.deg > kGoodDeg) {
        r.followed = false;
        r.failure = "frame " + std::to_string(i) + " TRACKING " + std::to_string(e.mm) + " mm, " +
                    std::to_string(e.deg) + " deg off";
      }
    }
  }
  return r;
}

json tracker_speed_limit(const ExperimentOptions&) {
  const scene::Model model =
      scene::load_model(experiments::source_path("deploy/models/ship_part.obj"));
  const geometry::CameraModel camera{geometry::CameraIntrinsics{}};  // 640x480, f 800
  const Eigen::Vector3d target(0, 0, 0.01);
  const Eigen::Isometry3d centre =
      experiments::look_at(target + 0.45 * Eigen::Vector3d(0.35, -0.55, 0.75).normalized(), target);
  const std::vector<double> speeds{0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0};
  json out = json::array();
  for (const std::string prediction : {"none", "constant_velocity", "joints"}) {
    json j = {{"experiment", "tracker_speed_limit"},
              {"prediction", prediction},
              {"rate_hz", kRateHz},
              {"max_rad_s", 0},
              {"max_px_per_frame", 0}};
    for (double speed : speeds) {
      const SpeedRun r = run(model, camera, centre, speed, prediction);
      if (!r.followed) {
        j["first_not_followed_rad_s"] = speed;
        j["first_not_followed_px_per_frame"] = r.max_image_motion_px;
        j["failure"] = r.failure;
        break;
      }
      j["max_rad_s"] = speed;
      j["max_px_per_frame"] = r.max_image_motion_px;
    }
    out.push_back(j);
  }
  return out;
}

const experiments::Registration registration{
    "tracker_speed_limit",
    {"largest camera angular speed (rad/s at 25 Hz) and image motion (px/frame) the tracker "
     "follows without loss: no prediction, constant velocity, the joints' motion",
     tracker_speed_limit}};

}  // namespace
