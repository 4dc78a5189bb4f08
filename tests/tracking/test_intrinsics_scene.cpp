// On-line intrinsics (paper §2.6) on rendered images of the mock-up: the tracker's calibration
// starts with the focal length 4 % and the principal point 8 px off; over a short approach of
// the camera (distance and viewing direction change) the estimate must come back near the
// truth, and the IntrinsicsFilter's bookkeeping must hold.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <vigor/geometry/se3.hpp>
#include <vigor/scene/model.hpp>
#include <vigor/scene/renderer.hpp>
#include <vigor/edge_tracker/bsp_visibility.hpp>
#include <vigor/edge_tracker/edge_tracker.hpp>
#include <vigor/edge_tracker/intrinsics_filter.hpp>

#include "scene_views.hpp"

namespace vigor::edge_tracker {
namespace {

using geometry::CameraIntrinsics;
using geometry::CameraModel;

using testing::look_at;
using testing::ship_part_path;

// Frame i of a spiral approach: 0.45 m down to 0.30 m, azimuth over 40 deg, elevation 50-62 deg.
Eigen::Isometry3d approach(int i, int frames) {
  const double s = static_cast<double>(i) / (frames - 1);
  const double deg = std::numbers::pi / 180;
  const double distance = 0.45 - 0.15 * s;
  const double azimuth = (-70 + 40 * s) * deg, elevation = (50 + 12 * s) * deg;
  const Eigen::Vector3d target(0.03, 0, 0.01);
  const Eigen::Vector3d direction(std::cos(elevation) * std::cos(azimuth),
                                  std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  return look_at(target + distance * direction, target);
}

TEST(OnLineIntrinsics, RecoverAFourPercentFocalAndEightPixelPrincipalPointError) {
  const scene::Model model = scene::load_obj(ship_part_path());
  const CameraIntrinsics truth;
  CameraIntrinsics start = truth;
  start.fx *= 1.04;
  start.fy *= 1.04;
  start.cx += 8;
  start.cy -= 1;
  scene::RenderOptions render;
  render.noise_sigma = 2.0;
  scene::SceneRenderer renderer(model, CameraModel(truth), render);
  EdgeTrackerConfig config;
  config.solver.estimate_intrinsics = true;
  config.solver.intrinsics_prior_px = 50;
  EdgeTracker tracker(std::make_shared<BspVisibility>(model), CameraModel(start), config);
  constexpr int kFrames = 80;
  tracker.initialise(approach(0, kFrames));
  TrackResult r;
  for (int i = 0; i < kFrames; ++i) {
    r = tracker.track(renderer.render(approach(i, kFrames)).image);
    ASSERT_NE(r.status, TrackStatus::kLost) << "frame " << i << ": " << r.reason;
  }
  ASSERT_EQ(r.status, TrackStatus::kTracking);
  const double focal_percent =
      100 * std::max(std::abs(r.intrinsics.fx - truth.fx), std::abs(r.intrinsics.fy - truth.fy)) /
      truth.fx;
  const double principal_px = std::hypot(r.intrinsics.cx - truth.cx, r.intrinsics.cy - truth.cy);
  const Eigen::Isometry3d last = approach(kFrames - 1, kFrames);
  const double error_mm = 1e3 * (r.camera_from_object.translation() - last.translation()).norm();
  std::printf(
      "{\"test\":\"online_intrinsics\",\"focal_error_percent\":%.4f,"
      "\"principal_point_error_px\":%.3f,\"translation_error_mm\":%.3f,"
      "\"std_fx_px\":%.3f}\n",
      focal_percent, principal_px, error_mm, r.intrinsics_std_px(0));
  EXPECT_LT(focal_percent, 1.0);  // from 4 %
  EXPECT_LT(principal_px, 3.0);   // from 8.1 px
  EXPECT_LT(error_mm, 2.0);       // a 4 % focal error alone costs ~13 mm of depth at 0.3 m
  EXPECT_GT(r.intrinsics_std_px.minCoeff(), 0.0);
  EXPECT_LT(r.intrinsics_std_px.maxCoeff(), 50.0);  // the images have added information
  EXPECT_EQ(tracker.camera().intrinsics().fx, r.intrinsics.fx);  // tracks with its estimate
}

TEST(IntrinsicsFilter, AccumulatesFadesAndNeverForgetsTheBasePrior) {
  const CameraIntrinsics calibration;
  IntrinsicsFilter filter(calibration, {10.0, 4.0});  // std 10 px, memory 4 frames
  EXPECT_NEAR(filter.standard_deviations()(0), 10.0, 1e-9);
  EXPECT_DOUBLE_EQ(filter.prior().mean(2), calibration.cx);
  // Frames that see fx only, 1 px std each: information 1 per frame, fading by 3/4.
  Eigen::Matrix4d information = Eigen::Matrix4d::Zero();
  information(0, 0) = 1.0;
  CameraIntrinsics estimate = calibration;
  estimate.fx = 805;
  for (int i = 0; i < 50; ++i) filter.update(estimate, information);
  // Steady state: base + 1 / (1 - 3/4) = 0.01 + 4.
  EXPECT_NEAR(filter.prior().information(0, 0), 0.01 + 4.0, 1e-5);  // 4 (3/4)^50 short
  EXPECT_NEAR(filter.prior().information(2, 2), 0.01, 1e-12);       // cx never observed: base only
  EXPECT_DOUBLE_EQ(filter.intrinsics().fx, 805);
  EXPECT_DOUBLE_EQ(filter.intrinsics().cx, calibration.cx);
  EXPECT_EQ(filter.intrinsics().width, calibration.width);
  // A non-finite frame is ignored.
  estimate.fx = std::nan("");
  filter.update(estimate, information);
  EXPECT_DOUBLE_EQ(filter.intrinsics().fx, 805);
  EXPECT_THROW(IntrinsicsFilter(calibration, {0.0, 4.0}), std::invalid_argument);
  EXPECT_THROW(IntrinsicsFilter(calibration, {1.0, 0.5}), std::invalid_argument);
}

}  // namespace
}  // namespace vigor::edge_tracker
