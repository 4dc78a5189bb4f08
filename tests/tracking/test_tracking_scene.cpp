// The whole tracking step on images of the mock-up (deploy/models/ship_part.obj) from the scene
// renderer: BSP visibility, textured table, sensor noise, lens distortion, occlusion.
#include <gtest/gtest.h>

#include <cstdlib>
#include <numbers>
#include <vigor/edge_tracker/bsp_visibility.hpp>
#include <vigor/edge_tracker/edge_tracker.hpp>
#include <vigor/geometry/se3.hpp>
#include <vigor/scene/model.hpp>
#include <vigor/scene/renderer.hpp>

#include "scene_views.hpp"

namespace vigor::edge_tracker {
namespace {

using geometry::CameraIntrinsics;
using geometry::CameraModel;
using geometry::Vector6d;

using testing::look_at;
using testing::ship_part_path;

Eigen::Isometry3d offset(const Eigen::Isometry3d& truth, double mm, double deg, unsigned variant) {
  Vector6d xi;
  const double s = variant % 2 ? 1 : -1;
  xi << 0.5 * s, -0.7, 0.5, 0.6, -0.3 * s, 0.74;
  xi.head<3>() = xi.head<3>().normalized() * mm * 1e-3;
  xi.tail<3>() = xi.tail<3>().normalized() * deg * std::numbers::pi / 180;
  return truth * geometry::se3_exp(xi);
}

struct PoseError {
  double mm, deg;
};
PoseError pose_error(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  return {1e3 * (estimate.translation() - truth.translation()).norm(),
          geometry::so3_log(estimate.linear() * truth.linear().transpose()).norm() * 180 /
              std::numbers::pi};
}

class TrackingScene : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = scene::load_obj(ship_part_path());
    truth_ = look_at({0.17, -0.24, 0.27}, {0.0, 0.0, 0.01});
  }

  // Tracks `frames` fresh renders (new noise each) of the static scene from `start`.
  TrackResult run(const CameraModel& camera, const scene::RenderOptions& options,
                  const Eigen::Isometry3d& start, int frames,
                  std::vector<TrackResult>* all = nullptr) {
    scene::SceneRenderer renderer(model_, camera, options);
    EdgeTracker tracker(std::make_shared<BspVisibility>(model_), camera);
    tracker.initialise(start);
    TrackResult r;
    for (int i = 0; i < frames; ++i) {
      r = tracker.track(renderer.render(truth_).image);
      if (all) all->push_back(r);
    }
    return r;
  }

  scene::Model model_;
  Eigen::Isometry3d truth_;
};

// Converges to the ground truth, and to the same pose as a tracker started at the truth (the
// basin of convergence contains a 5 mm / 2 deg error).
TEST_F(TrackingScene, ConvergesFromFiveMillimetresAndTwoDegreesOff) {
  const CameraModel camera{CameraIntrinsics{}};
  const TrackResult reference = run(camera, {}, truth_, 6);
  ASSERT_EQ(reference.status, TrackStatus::kTracking) << reference.reason;
  for (unsigned variant = 0; variant < 2; ++variant) {
    std::vector<TrackResult> all;
    const TrackResult r = run(camera, {}, offset(truth_, 5.0, 2.0, variant), 6, &all);
    ASSERT_EQ(r.status, TrackStatus::kTracking) << r.reason;
    const PoseError to_fixed_point = pose_error(r.camera_from_object, reference.camera_from_object);
    const PoseError to_truth = pose_error(r.camera_from_object, truth_);
    std::printf(
        "{\"test\":\"scene_converge\",\"variant\":%u,\"to_fixed_point_mm\":%.5f,"
        "\"to_fixed_point_deg\":%.5f,\"to_truth_mm\":%.5f,\"to_truth_deg\":%.5f,"
        "\"nodes\":%d,\"matched\":%d,\"residual_px\":%.4f,\"angle_deg\":%.2f}\n",
        variant, to_fixed_point.mm, to_fixed_point.deg, to_truth.mm, to_truth.deg, r.nodes_sampled,
        r.nodes_matched, r.residual_px, r.mean_projection_angle_deg);
    EXPECT_LT(to_fixed_point.mm, 0.1);
    EXPECT_LT(to_fixed_point.deg, 0.05);
    EXPECT_LT(to_truth.mm, 0.1);
    EXPECT_LT(to_truth.deg, 0.05);
    EXPECT_GT(r.nodes_sampled, 150);
    for (const auto& each : all) EXPECT_NE(each.status, TrackStatus::kLost) << each.reason;
  }
}

TEST_F(TrackingScene, ConvergesThroughLensDistortion) {
  CameraIntrinsics k;
  k.distortion_model = geometry::DistortionModel::kPlumbBob;
  k.distortion = {-0.22, 0.08, 0.0005, -0.0004, 0.0};
  const CameraModel camera(k);
  const TrackResult reference = run(camera, {}, truth_, 6);
  const TrackResult r = run(camera, {}, offset(truth_, 5.0, 2.0, 0), 6);
  ASSERT_EQ(r.status, TrackStatus::kTracking) << r.reason;
  const PoseError e = pose_error(r.camera_from_object, truth_);
  const PoseError f = pose_error(r.camera_from_object, reference.camera_from_object);
  std::printf(
      "{\"test\":\"scene_distortion\",\"to_truth_mm\":%.5f,\"to_truth_deg\":%.5f,"
      "\"to_fixed_point_mm\":%.5f}\n",
      e.mm, e.deg, f.mm);
  EXPECT_LT(f.mm, 0.1);
  EXPECT_LT(f.deg, 0.05);
  EXPECT_LT(e.mm, 0.1);
  EXPECT_LT(e.deg, 0.05);
}

TEST_F(TrackingScene, StaticJitterIsSmall) {
  // Paper §2.5.1: r.m.s. 0.03 mm and 0.015 deg at 30 cm over 100 frames of a still scene.
  const CameraModel camera{CameraIntrinsics{}};
  std::vector<TrackResult> all;
  run(camera, {}, truth_, 40, &all);
  Eigen::Vector3d mean_t = Eigen::Vector3d::Zero();
  const int skip = 5;
  for (size_t i = skip; i < all.size(); ++i) {
    ASSERT_EQ(all[i].status, TrackStatus::kTracking) << all[i].reason;
    mean_t += all[i].camera_from_object.translation();
  }
  mean_t /= static_cast<double>(all.size() - skip);
  double ss_t = 0, ss_r = 0;
  for (size_t i = skip; i < all.size(); ++i) {
    ss_t += (all[i].camera_from_object.translation() - mean_t).squaredNorm();
    ss_r += std::pow(pose_error(all[i].camera_from_object, all.back().camera_from_object).deg, 2);
  }
  const double rms_mm = 1e3 * std::sqrt(ss_t / (all.size() - skip));
  const double rms_deg = std::sqrt(ss_r / (all.size() - skip));
  const PoseError bias = pose_error(all.back().camera_from_object, truth_);
  std::printf(
      "{\"test\":\"scene_jitter\",\"rms_mm\":%.5f,\"rms_deg\":%.5f,\"bias_mm\":%.5f,"
      "\"bias_deg\":%.5f,\"sigma_t_mm_predicted\":%.5f}\n",
      rms_mm, rms_deg, bias.mm, bias.deg,
      1e3 * std::sqrt(all.back().covariance.topLeftCorner<3, 3>().trace()));
  EXPECT_LT(rms_mm, 0.03);  // the paper's figures at 30 cm
  EXPECT_LT(rms_deg, 0.015);
  EXPECT_LT(bias.mm, 0.1);
  EXPECT_LT(bias.deg, 0.05);
}

// The scene clear and with an occluder over 15 % of the part's image, and a tracker started
// 3 mm / 1 deg off.
struct OcclusionScene {
  explicit OcclusionScene(const scene::Model& model, const Eigen::Isometry3d& start)
      : clear(model, camera),
        occluded(model, camera, occluding()),
        tracker(std::make_shared<BspVisibility>(model), camera) {
    tracker.initialise(start);
  }
  static scene::RenderOptions occluding() {
    scene::RenderOptions options;
    options.occlusion.fraction = 0.15;
    return options;
  }
  CameraModel camera{CameraIntrinsics{}};
  scene::SceneRenderer clear, occluded;
  EdgeTracker tracker;
};

// An occluder arriving while TRACKING (a welder's arm, a hose) costs nodes, not the track.
TEST_F(TrackingScene, SurvivesPartialOcclusion) {
  OcclusionScene scene(model_, offset(truth_, 3.0, 1.0, 1));
  auto& [camera, clear, occluded, tracker] = scene;
  for (int i = 0; i < 4; ++i) tracker.track(clear.render(truth_).image);
  ASSERT_EQ(tracker.status(), TrackStatus::kTracking);
  TrackResult r;
  for (int i = 0; i < 4; ++i) r = tracker.track(occluded.render(truth_).image);
  ASSERT_EQ(r.status, TrackStatus::kTracking) << r.reason;
  const PoseError e = pose_error(r.camera_from_object, truth_);
  std::printf(
      "{\"test\":\"scene_occlusion\",\"error_mm\":%.5f,\"error_deg\":%.5f,\"matched\":%d,"
      "\"nodes\":%d}\n",
      e.mm, e.deg, r.nodes_matched, r.nodes_sampled);
  EXPECT_LT(e.mm, 0.1);
  EXPECT_LT(e.deg, 0.05);
}

// Started with a third of the contour hidden, the pose cannot show enough of itself to be
// trusted: the tracker stays INITIALISING and says why, and takes it once the view clears.
TEST_F(TrackingScene, AStartUnderHeavyOcclusionWaitsForTheViewToClear) {
  OcclusionScene scene(model_, offset(truth_, 3.0, 1.0, 1));
  auto& [camera, clear, occluded, tracker] = scene;
  TrackResult r;
  for (int i = 0; i < 6; ++i) {
    r = tracker.track(occluded.render(truth_).image);
    ASSERT_NE(r.status, TrackStatus::kTracking) << "frame " << i;
  }
  EXPECT_EQ(r.status, TrackStatus::kInitialising) << r.reason;
  EXPECT_NE(r.reason.find("visible contour"), std::string::npos) << r.reason;
  EXPECT_LT(r.verification.contour_explained, tracker.config().verification.min_contour_explained);
  for (int i = 0; i < 4; ++i) r = tracker.track(clear.render(truth_).image);
  EXPECT_EQ(r.status, TrackStatus::kTracking) << r.reason;
  EXPECT_LT(pose_error(r.camera_from_object, truth_).mm, 0.1);
}

TEST_F(TrackingScene, BlankImageIsLost) {
  const CameraModel camera{CameraIntrinsics{}};
  scene::SceneRenderer renderer(model_, camera, {});
  EdgeTracker tracker(std::make_shared<BspVisibility>(model_), camera);
  tracker.initialise(truth_);
  for (int i = 0; i < 4; ++i) tracker.track(renderer.render(truth_).image);
  ASSERT_EQ(tracker.status(), TrackStatus::kTracking);
  const TrackResult lost = tracker.track(cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)));
  EXPECT_EQ(lost.status, TrackStatus::kLost);
  EXPECT_FALSE(lost.reason.empty());
  EXPECT_TRUE(geometry::is_finite(lost.camera_from_object));
  // The object gone from the view (camera looking at empty table): LOST too.
  const Eigen::Isometry3d away = look_at({0.17, -0.24, 0.27}, {0.4, 0.3, 0.0});
  const TrackResult gone = tracker.track(renderer.render(away).image);
  EXPECT_EQ(gone.status, TrackStatus::kLost) << "nodes " << gone.nodes_sampled;
}

}  // namespace
}  // namespace vigor::edge_tracker
