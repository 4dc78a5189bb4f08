// The whole tracking step on hand-drawn images of a box, and the LOST checks.
#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <numbers>
#include <set>
#include <opencv2/imgproc.hpp>
#include <random>

#include "box_scene.hpp"
#include "synthetic_images.hpp"
#include "vigor/geometry/se3.hpp"
#include "vigor/edge_tracker/edge_tracker.hpp"

namespace vigor::edge_tracker {
namespace {

using geometry::CameraIntrinsics;
using geometry::CameraModel;
using geometry::Vector6d;

class EdgeTrackerTest : public ::testing::Test {
 protected:
  EdgeTrackerTest()
      : camera_(CameraIntrinsics{}),
        visibility_(std::make_shared<BoxVisibility>()),
        image_(visibility_->box.render(camera_, kTruth)) {}
  CameraModel camera_;
  std::shared_ptr<BoxVisibility> visibility_;
  cv::Mat image_;
};

TEST_F(EdgeTrackerTest, ConvergesFromFiveMillimetresAndTwoDegreesOff) {
  EdgeTracker tracker(visibility_, camera_);
  EXPECT_FALSE(tracker.initialised());
  tracker.initialise(offset_pose(5.0, 2.0));
  EXPECT_EQ(tracker.status(), TrackStatus::kInitialising);
  std::vector<TrackStatus> statuses;
  TrackResult r;
  for (int frame = 0; frame < 5; ++frame) {
    r = tracker.track(image_);
    statuses.push_back(r.status);
    ASSERT_NE(r.status, TrackStatus::kLost) << r.reason;
  }
  EXPECT_EQ(statuses[0], TrackStatus::kInitialising);
  EXPECT_EQ(statuses[1], TrackStatus::kInitialising);
  EXPECT_EQ(statuses[2], TrackStatus::kTracking);  // frames_to_confirm = 3
  EXPECT_EQ(r.status, TrackStatus::kTracking);
  const Errors e = errors(r.camera_from_object);
  EXPECT_LT(e.mm, 0.1);
  EXPECT_LT(e.deg, 0.05);
  EXPECT_GT(r.nodes_sampled, 80);
  EXPECT_GT(r.nodes_matched, 0.8 * r.nodes_sampled);
  EXPECT_LT(r.residual_px, 0.2);
  EXPECT_LT(r.mean_projection_angle_deg, 10);
  EXPECT_GT(r.quality, 0.7);
  EXPECT_TRUE(r.reason.empty());
  EXPECT_TRUE(r.covariance.allFinite());
  EXPECT_GT(r.covariance.diagonal().minCoeff(), 0.0);
  EXPECT_GT(tracker.polarity().known_edges(), 5);  // learned from the image
  RecordProperty("error_mm", std::to_string(e.mm));
  RecordProperty("error_deg", std::to_string(e.deg));
}

TEST_F(EdgeTrackerTest, BlankImageIsLostAndTheTrackerRecoversFromTheLastGoodPose) {
  EdgeTracker tracker(visibility_, camera_);
  tracker.initialise(offset_pose(2.0, 1.0));
  for (int i = 0; i < 4; ++i) ASSERT_NE(tracker.track(image_).status, TrackStatus::kLost);
  ASSERT_EQ(tracker.status(), TrackStatus::kTracking);
  const Eigen::Isometry3d good = tracker.pose();

  const cv::Mat blank(image_.size(), CV_8UC1, cv::Scalar(128));
  const TrackResult lost = tracker.track(blank);
  EXPECT_EQ(lost.status, TrackStatus::kLost);
  EXPECT_FALSE(lost.reason.empty());
  EXPECT_TRUE(geometry::is_finite(lost.camera_from_object));
  EXPECT_TRUE(lost.camera_from_object.isApprox(good));
  EXPECT_EQ(lost.nodes_matched, 0);

  // Noise only: also LOST (no consistent edges).
  cv::Mat noise(image_.size(), CV_8UC1);
  cv::randu(noise, 0, 255);
  EXPECT_EQ(tracker.track(noise).status, TrackStatus::kLost);

  const TrackResult back = tracker.track(image_);
  EXPECT_EQ(back.status, TrackStatus::kInitialising) << back.reason;
  tracker.track(image_);
  EXPECT_EQ(tracker.track(image_).status, TrackStatus::kTracking);
}

TEST_F(EdgeTrackerTest, BadImagesAreLostWithAReason) {
  EdgeTracker tracker(visibility_, camera_);
  EXPECT_NE(tracker.track(image_).reason.find("not initialised"), std::string::npos);
  tracker.initialise(kTruth);
  const TrackResult small = tracker.track(cv::Mat(240, 320, CV_8UC1, cv::Scalar(0)));
  EXPECT_EQ(small.status, TrackStatus::kLost);
  EXPECT_NE(small.reason.find("320x240"), std::string::npos) << small.reason;
  EXPECT_NE(small.reason.find("640x480"), std::string::npos) << small.reason;
  cv::Mat colour;
  cv::cvtColor(image_, colour, cv::COLOR_GRAY2BGR);
  EXPECT_NE(tracker.track(colour).reason.find("CV_8UC1"), std::string::npos);
  EXPECT_NE(tracker.track(cv::Mat()).reason.find("empty"), std::string::npos);
  EXPECT_TRUE(geometry::is_finite(tracker.track(cv::Mat()).camera_from_object));
}

TEST_F(EdgeTrackerTest, RefusesANonFinitePoseAndTooFewVisibleNodes) {
  EdgeTracker tracker(visibility_, camera_);
  Eigen::Isometry3d nan_pose = kTruth;
  nan_pose.translation().x() = std::nan("");
  EXPECT_THROW(tracker.initialise(nan_pose), std::invalid_argument);
  // The model entirely outside the view.
  tracker.initialise(geometry::from_translation_rotvec({2.0, 0, 0.45}, {2.5, 0.6, 0.3}));
  const TrackResult r = tracker.track(image_);
  EXPECT_EQ(r.status, TrackStatus::kLost);
  EXPECT_NE(r.reason.find("nodes on visible edges"), std::string::npos) << r.reason;
}

TEST_F(EdgeTrackerTest, AModelThatDoesNotMatchTheImageIsLostWithAReason) {
  // The image shows the 16 x 12 x 8 cm box; the tracker's model is a 12 x 20 x 6 cm one.
  EdgeTracker tracker(std::make_shared<BoxVisibility>(Box(0.06, 0.10, 0.03)), camera_);
  tracker.initialise(kTruth);
  int lost = 0;
  for (int frame = 0; frame < 8; ++frame) {
    const TrackResult r = tracker.track(image_);
    EXPECT_NE(r.status, TrackStatus::kTracking) << "frame " << frame;
    EXPECT_TRUE(geometry::is_finite(r.camera_from_object));
    if (r.status == TrackStatus::kLost) {
      ++lost;
      EXPECT_FALSE(r.reason.empty());
    }
  }
  EXPECT_GE(lost, 6);
}

TEST_F(EdgeTrackerTest, NonFiniteModelGeometryIsLostNotANonFinitePose) {
  std::vector<ModelSegment> segments = visibility_->box.visible_edges(kTruth);
  for (auto& s : segments) s.start.x() = std::numeric_limits<double>::infinity();
  segments[0].end.y() = std::nan("");
  EdgeTracker tracker(std::make_shared<FixedSegments>(segments), camera_);
  tracker.initialise(kTruth);
  const TrackResult r = tracker.track(image_);
  EXPECT_EQ(r.status, TrackStatus::kLost);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_TRUE(geometry::is_finite(r.camera_from_object));
  EXPECT_TRUE(r.camera_from_object.isApprox(kTruth));
}

TEST_F(EdgeTrackerTest, InitialisesFromCorrespondences) {
  EdgeTracker tracker(visibility_, camera_);
  std::vector<Eigen::Vector2d> pixels;
  std::vector<Eigen::Vector3d> points;
  std::mt19937 rng(1);
  std::normal_distribution<double> click(0, 0.7);  // a human's clicks
  for (int i : {0, 1, 2, 4, 6, 7}) {
    Eigen::Vector2d p;
    camera_.project(kTruth * visibility_->box.v[i], p);
    pixels.push_back(p + Eigen::Vector2d(click(rng), click(rng)));
    points.push_back(visibility_->box.v[i]);
  }
  const PnpResult pnp = tracker.initialise_from_correspondences(pixels, points);
  ASSERT_TRUE(pnp.ok) << pnp.reason;
  EXPECT_EQ(tracker.status(), TrackStatus::kInitialising);
  TrackResult r;
  for (int i = 0; i < 4; ++i) r = tracker.track(image_);
  EXPECT_EQ(r.status, TrackStatus::kTracking) << r.reason;
  EXPECT_LT(errors(r.camera_from_object).mm, 0.1);
  EXPECT_FALSE(tracker.initialise_from_correspondences({pixels[0]}, {points[0]}).ok);
}

TEST_F(EdgeTrackerTest, FollowsAMovingObject) {
  EdgeTracker tracker(visibility_, camera_);
  tracker.initialise(kTruth);
  double worst_mm = 0;
  for (int frame = 0; frame < 12; ++frame) {
    // 1.5 mm and 0.4 deg per frame: a robot servoing at 25 Hz.
    Vector6d xi;
    xi << 1.5e-3 * frame, -0.8e-3 * frame, 1.0e-3 * frame, 0.007 * frame, -0.004 * frame, 0.003 * frame;
    const Eigen::Isometry3d truth = kTruth * geometry::se3_exp(xi);
    const TrackResult r = tracker.track(visibility_->box.render(camera_, truth));
    ASSERT_NE(r.status, TrackStatus::kLost) << "frame " << frame << ": " << r.reason;
    worst_mm = std::max(worst_mm, 1e3 * (r.camera_from_object.translation() - truth.translation()).norm());
  }
  EXPECT_LT(worst_mm, 0.2);
}

TEST_F(EdgeTrackerTest, OnLineIntrinsicsStayAtTheCalibrationWhenItIsRight) {
  EdgeTrackerConfig config;
  config.solver.estimate_intrinsics = true;
  EdgeTracker tracker(visibility_, camera_, config);
  tracker.initialise(offset_pose(2.0, 1.0));
  TrackResult r;
  for (int i = 0; i < 6; ++i) r = tracker.track(image_);
  ASSERT_EQ(r.status, TrackStatus::kTracking) << r.reason;
  const CameraIntrinsics nominal;
  EXPECT_NEAR(r.intrinsics.fx, nominal.fx, 1.0);
  EXPECT_NEAR(r.intrinsics.fy, nominal.fy, 1.0);
  EXPECT_NEAR(r.intrinsics.cx, nominal.cx, 1.0);
  EXPECT_NEAR(r.intrinsics.cy, nominal.cy, 1.0);
  EXPECT_LT(errors(r.camera_from_object).mm, 0.2);
  EXPECT_EQ(tracker.camera().intrinsics().fx, r.intrinsics.fx);  // the tracker uses its estimate
}

TEST(TrackQuality, NamesEachReason) {
  const CameraModel camera(CameraIntrinsics{});
  // 40 nodes on a vertical image edge at x = 320 (dark left, bright right).
  const cv::Mat image = testing::render_half_plane(640, 480, {320, 240}, {1, 0}, 200, 50, 8);
  std::vector<Measurement> measurements;
  PoseSolution s;
  s.valid = true;
  s.covariance = 1e-8 * geometry::Matrix6d::Identity();
  for (int i = 0; i < 40; ++i) {
    TrackingNode node;
    node.pixel = {320, 100.0 + 7 * i};
    node.point_object = camera.unproject(node.pixel);  // at depth 1 m in front
    node.normal = {1, 0};
    measurements.push_back({node, {{0.0, 150.0}}});
    s.weights.push_back(1.0);
    s.chosen.push_back(0);
    s.residuals.push_back(0.0);
  }
  s.camera_from_object = Eigen::Isometry3d::Identity();
  s.residual_rms_px = 0.1;
  const TrackQuality quality;
  const Eigen::Isometry3d start = s.camera_from_object;
  QualityReport q = quality.assess(image, measurements, s, start, camera);
  EXPECT_FALSE(q.lost) << q.reason;
  EXPECT_LT(q.mean_projection_angle_deg, 1.0);

  auto bad = s;
  bad.residual_rms_px = 3;
  EXPECT_NE(quality.assess(image, measurements, bad, start, camera).reason.find("residual"),
            std::string::npos);
  bad = s;
  for (int i = 0; i < 35; ++i) bad.weights[i] = 0.1;
  EXPECT_NE(quality.assess(image, measurements, bad, start, camera).reason.find("matched"),
            std::string::npos);
  const Eigen::Isometry3d far = geometry::from_translation_rotvec({0.2, 0, 0}, {0, 0, 0});
  EXPECT_NE(quality.assess(image, measurements, s, far, camera).reason.find("implausible jump"),
            std::string::npos);
  auto turned = measurements;  // model normals along the edge: gradients at 90 deg to them
  for (auto& m : turned) m.node.normal = {0, 1};
  EXPECT_NE(quality.assess(image, turned, s, start, camera).reason.find("projection-angle"),
            std::string::npos);
  bad = s;
  bad.camera_from_object.matrix()(0, 0) = std::nan("");
  EXPECT_NE(quality.assess(image, measurements, bad, start, camera).reason.find("non-finite"),
            std::string::npos);
  EXPECT_NE(quality.assess(image, {measurements.begin(), measurements.begin() + 10}, s, start,
                           camera)
                .reason.find("only 10 nodes"),
            std::string::npos);
}

}  // namespace
}  // namespace vigor::edge_tracker

namespace vigor::edge_tracker {
namespace {

// The box moving sideways in the image at 5.3 px a frame (25 Hz), as under the servo's speed
// limit, and a stream that skips four frames (a GigE stall seen in the simulated cell): the
// image then moves 27 px between two frames, more than twice the search's 12 px.
struct SkippedFrames {
  static Eigen::Isometry3d truth(int frame) {
    return Eigen::Translation3d(0.003 * frame, 0, 0) * kTruth;  // 3 mm a frame at 0.45 m
  }
  static int64_t stamp_ns(int frame) { return 1'000'000'000LL + frame * 40'000'000LL; }
  // Tracks frames 0-7, then frame 12; the result of frame 12.
  static TrackResult run(bool predict) {
    const CameraModel camera{CameraIntrinsics{}};
    auto visibility = std::make_shared<BoxVisibility>();
    EdgeTrackerConfig config;
    config.predict_motion = predict;
    EdgeTracker tracker(visibility, camera, config);
    tracker.initialise(truth(0));
    for (int frame = 0; frame < 8; ++frame) {
      const TrackResult r =
          tracker.track(visibility->box.render(camera, truth(frame)), stamp_ns(frame));
      EXPECT_NE(r.status, TrackStatus::kLost) << "frame " << frame << ": " << r.reason;
    }
    EXPECT_EQ(tracker.status(), TrackStatus::kTracking);
    return tracker.track(visibility->box.render(camera, truth(12)), stamp_ns(12));
  }
};

TEST(EdgeTrackerMotion, FourSkippedFramesAtSpeedAreBridgedByThePredictedPose) {
  const TrackResult predicted = SkippedFrames::run(true);
  EXPECT_EQ(predicted.status, TrackStatus::kTracking) << predicted.reason;
  const double error_mm =
      1e3 * (predicted.camera_from_object.translation() - SkippedFrames::truth(12).translation())
                .norm();
  EXPECT_LT(error_mm, 0.2);
  // The same frames without the prediction: the check that this test can fail.
  const TrackResult unpredicted = SkippedFrames::run(false);
  const double unpredicted_mm =
      1e3 *
      (unpredicted.camera_from_object.translation() - SkippedFrames::truth(12).translation())
          .norm();
  EXPECT_TRUE(unpredicted.status == TrackStatus::kLost || unpredicted_mm > 1.0)
      << "without prediction frame 12 tracked to " << unpredicted_mm << " mm";
}

TEST(EdgeTrackerMotion, PredictorExtrapolatesAtConstantVelocityAndNotPastItsLimit) {
  MotionPredictor predictor(5);
  const Eigen::Isometry3d a = kTruth;
  const Eigen::Isometry3d b = Eigen::Translation3d(0.002, 0, 0) * kTruth;
  EXPECT_TRUE(predictor.predict(b, 80).isApprox(b)) << "no velocity before two frames";
  predictor.observe(a, 0);
  predictor.observe(b, 40);
  const Eigen::Isometry3d at_120 = predictor.predict(b, 120);  // two frames ahead
  EXPECT_NEAR(at_120.translation().x() - b.translation().x(), 0.004, 1e-9);
  EXPECT_TRUE(predictor.predict(b, 40).isApprox(b)) << "not ahead: unchanged";
  EXPECT_TRUE(predictor.predict(b, 40 + 6 * 40).isApprox(b)) << "6 frames > 5: unchanged";
  predictor.reset();
  EXPECT_TRUE(predictor.predict(b, 120).isApprox(b));
}

}  // namespace
}  // namespace vigor::edge_tracker
