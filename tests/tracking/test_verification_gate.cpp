// The gate before TRACKING (PoseVerifier) and the starts tried while INITIALISING: a wrong start
// never reaches TRACKING, a right one still does, and a start off by more than the search range
// is brought in by the start hypotheses.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "box_scene.hpp"
#include "vigor/edge_tracker/edge_tracker.hpp"

namespace vigor::edge_tracker {
namespace {

// The box turned by `deg` about the line of sight through its centre.
Eigen::Isometry3d turned_about_line_of_sight(double deg) {
  const Eigen::Vector3d c = kTruth.translation();
  return Eigen::Translation3d(c) * Eigen::AngleAxisd(deg * std::numbers::pi / 180, c.normalized()) *
         Eigen::Translation3d(-c) * kTruth;
}

struct GateRun {
  int tracking_frames = 0, lost_frames = 0;
  TrackResult last;
  Verification confirmed_by;  // of the frame that turned TRACKING
  int first_hypothesis = -1;  // the start hypothesis the first frame kept
  std::string reasons;        // the distinct reasons seen
};

GateRun run(const EdgeTrackerConfig& config, const Eigen::Isometry3d& start, const cv::Mat& image,
            int frames = 12) {
  const CameraModel camera{CameraIntrinsics{}};
  EdgeTracker tracker(std::make_shared<BoxVisibility>(), camera, config);
  tracker.initialise(start);
  GateRun r;
  for (int i = 0; i < frames; ++i) {
    r.last = tracker.track(image);
    if (i == 0) r.first_hypothesis = r.last.hypothesis;
    if (r.last.status == TrackStatus::kTracking && r.tracking_frames++ == 0) {
      r.confirmed_by = r.last.verification;
    }
    if (r.last.status == TrackStatus::kLost) ++r.lost_frames;
    if (!r.last.reason.empty() && r.reasons.find(r.last.reason) == std::string::npos) {
      r.reasons += r.last.reason + "; ";
    }
  }
  return r;
}

double error_mm(const Eigen::Isometry3d& pose) {
  return 1e3 * (pose.translation() - kTruth.translation()).norm();
}

// The tracker before the gate and the start hypotheses existed: one start, the tracking search.
EdgeTrackerConfig ungated() {
  EdgeTrackerConfig config;
  config.verification.min_contour_explained = 0;
  config.verification.min_gradient_agreement = 0;
  config.verification.max_jump_px = 1e6;
  config.initialisation.hypotheses = 1;
  config.initialisation.range_px = config.search.range_px;
  config.initialisation.passes = config.passes_per_frame;
  return config;
}

class VerificationGate : public ::testing::Test {
 protected:
  CameraModel camera_{CameraIntrinsics{}};
  cv::Mat image_ = Box().render(camera_, kTruth);
};

// The box with another, darker box beside it (a neighbouring part, a fixture), and starts 10-40
// mm and 5-30 deg off: from some, the fit settles with part of the model on the other box's
// edges, a wrong pose whose matched edges fit well (TrackQuality passes it). Such poses explained
// 0.32-0.72 of the visible contour with 0.28-0.63 of the nodes on aligned gradients; right ones
// 0.99 and 1.0.
TEST_F(VerificationGate, AWrongStartNearADistractorNeverReachesTracking) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int wrong_gated = 0, wrong_ungated = 0, right_gated = 0;
  for (int scene = 0; scene < 4; ++scene) {
    const Box other = scene % 2 ? Box(0.05, 0.04, 0.03) : Box(0.1, 0.07, 0.03);
    Vector6d turn;
    turn << 0, 0, 0, 0.1, 0.2 * scene, 0.3;
    const Eigen::Isometry3d other_pose =
        Eigen::Translation3d(0.02 * (scene + 1), 0.01 * scene, 0.02) * kTruth *
        geometry::se3_exp(turn);
    std::vector<testing::GreyPolygon> polygons = other.polygons(camera_, other_pose);
    for (auto& p : polygons) p.grey *= 0.6;
    const auto box = Box().polygons(camera_, kTruth);
    polygons.insert(polygons.end(), box.begin(), box.end());
    const cv::Mat image = testing::render_polygons(640, 480, polygons, 40, 8);
    for (int i = 0; i < 30; ++i) {
      Vector6d xi;
      for (int k = 0; k < 6; ++k) xi(k) = u(rng);
      const double mm = 10 + 30 * std::abs(u(rng)), deg = 5 + 25 * std::abs(u(rng));
      xi.head<3>() = xi.head<3>().normalized() * mm * 1e-3;
      xi.tail<3>() = xi.tail<3>().normalized() * deg * std::numbers::pi / 180;
      const Eigen::Isometry3d start = kTruth * geometry::se3_exp(xi);
      const GateRun gated = run({}, start, image);
      const bool right = error_mm(gated.last.camera_from_object) < 1;
      if (gated.tracking_frames > 0) (right ? right_gated : wrong_gated)++;
      EXPECT_FALSE(gated.tracking_frames > 0 && !right)
          << "scene " << scene << " start " << i << ": TRACKING "
          << error_mm(gated.last.camera_from_object) << " mm off, contour "
          << gated.confirmed_by.contour_explained;
      const GateRun before = run(ungated(), start, image);
      if (before.tracking_frames > 0 && error_mm(before.last.camera_from_object) > 1)
        ++wrong_ungated;
    }
  }
  EXPECT_EQ(wrong_gated, 0);
  EXPECT_GT(right_gated, 60) << "the gate must not refuse the right poses";
  // The check that this test can fail: without the gate wrong poses reach TRACKING.
  EXPECT_GT(wrong_ungated, 3);
  RecordProperty("wrong_tracking_ungated", wrong_ungated);
  RecordProperty("right_tracking_gated", right_gated);
}

TEST_F(VerificationGate, AStartTurnedByHalfAFaceNeverReachesTracking) {
  for (double deg : {35.0, 60.0, 90.0}) {
    const GateRun gated = run({}, turned_about_line_of_sight(deg), image_);
    // Either it finds the true pose (the hypotheses may bring it back) or it never says TRACKING.
    if (gated.tracking_frames > 0) {
      EXPECT_LT(error_mm(gated.last.camera_from_object), 0.5) << deg << " deg: " << gated.reasons;
    } else {
      EXPECT_NE(gated.last.status, TrackStatus::kTracking) << deg << " deg";
    }
  }
}

TEST_F(VerificationGate, ARightStartStillReachesTrackingWithTheEvidence) {
  const GateRun r = run({}, offset_pose(5, 2), image_, 5);
  EXPECT_EQ(r.last.status, TrackStatus::kTracking) << r.reasons;
  EXPECT_LT(error_mm(r.last.camera_from_object), 0.1);
  // The first frames carry the verification's figures.
  const CameraModel camera{CameraIntrinsics{}};
  EdgeTracker tracker(std::make_shared<BoxVisibility>(), camera);
  tracker.initialise(offset_pose(5, 2));
  const TrackResult first = tracker.track(image_);
  EXPECT_EQ(first.status, TrackStatus::kInitialising);
  EXPECT_GT(first.verification.contour_explained, 0.9);
  EXPECT_GT(first.verification.gradient_agreement, 0.9);
  EXPECT_FALSE(first.verification.jump_px) << "no stability on the first frame after a start";
  const TrackResult second = tracker.track(image_);
  ASSERT_TRUE(second.verification.jump_px);
  EXPECT_LT(*second.verification.jump_px, 0.5);
}

TEST_F(VerificationGate, AStartBeyondTheSearchRangeIsBroughtInByAShiftedHypothesis) {
  // 40 px to the side in the image: beyond the initial search (24 px), within a shifted start.
  const auto& k = camera_.intrinsics();
  const double dx = 40 * kTruth.translation().z() / k.fx;
  const Eigen::Isometry3d start = Eigen::Translation3d(dx, 0, 0) * kTruth;
  const GateRun with = run({}, start, image_, 6);
  EXPECT_EQ(with.last.status, TrackStatus::kTracking) << with.reasons;
  EXPECT_LT(error_mm(with.last.camera_from_object), 0.2);
  // The start shifted 24 px the other way (-x, the third hypothesis) is the one that was kept.
  EXPECT_EQ(with.first_hypothesis, 2);
  EdgeTrackerConfig single;
  single.initialisation.hypotheses = 1;
  const GateRun without = run(single, start, image_, 6);
  EXPECT_TRUE(without.last.status != TrackStatus::kTracking ||
              error_mm(without.last.camera_from_object) > 1.0)
      << "one start alone found the box too: the test shows nothing";
}

TEST(PoseVerifier, RefusesNonsenseLimits) {
  EXPECT_THROW(PoseVerifier({.min_contour_explained = 1.5}), std::invalid_argument);
  EXPECT_THROW(PoseVerifier({.max_jump_px = 0}), std::invalid_argument);
  EdgeTrackerConfig config;
  config.initialisation.hypotheses = 8;
  EXPECT_THROW(
      EdgeTracker(std::make_shared<BoxVisibility>(), CameraModel{CameraIntrinsics{}}, config),
      std::invalid_argument);
}

}  // namespace
}  // namespace vigor::edge_tracker
