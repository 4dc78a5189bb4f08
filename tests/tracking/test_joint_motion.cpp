// The camera's motion from the robot's joints (JointMotion) and the tracker's use of a motion
// source: a camera that jumps between frames is followed because the search starts where the
// joints put it.
#include <gtest/gtest.h>

#include "box_scene.hpp"
#include "vigor/edge_tracker/edge_tracker.hpp"
#include "vigor/edge_tracker/joint_motion.hpp"
#include "vigor/kinematics/rx90.hpp"

namespace vigor::edge_tracker {
namespace {

using kinematics::JointVector;

constexpr int64_t kMs = 1'000'000;

JointVector joints(double a, double b, double c, double d, double e, double f) {
  JointVector q;
  q << a, b, c, d, e, f;
  return q;
}

const Eigen::Isometry3d kMount = geometry::from_translation_rotvec({0, 0.08, -0.05}, {0, 0, 0});

TEST(JointMotion, JointsBetweenStatesAreInterpolatedAndJustAfterTheLastExtrapolated) {
  JointMotion motion(kinematics::rx90_model(), kMount);
  const JointVector q0 = joints(0, -0.9, -1.7, 0, -0.5, 0);
  const JointVector v = joints(0.2, 0, 0, 0, 0, -0.1);
  EXPECT_FALSE(motion.joints_at(0)) << "no state yet";
  ASSERT_TRUE(motion.observe(100 * kMs, q0, v));
  ASSERT_TRUE(motion.observe(104 * kMs, q0 + 0.004 * v, v));
  EXPECT_FALSE(motion.observe(102 * kMs, q0, v)) << "out of order";
  EXPECT_FALSE(motion.observe(108 * kMs, JointVector::Constant(NAN), v)) << "not finite";
  EXPECT_TRUE(motion.joints_at(102 * kMs)->isApprox(q0 + 0.002 * v));
  EXPECT_TRUE(motion.joints_at(154 * kMs)->isApprox(q0 + 0.054 * v)) << "50 ms after the last";
  EXPECT_FALSE(motion.joints_at(99 * kMs)) << "before the history";
  EXPECT_FALSE(motion.joints_at(205 * kMs)) << "more than 100 ms after the last state";
  // Two states far apart say nothing about the path between them.
  ASSERT_TRUE(motion.observe(404 * kMs, q0 + 0.1 * v, v));
  EXPECT_FALSE(motion.joints_at(300 * kMs));
}

TEST(JointMotion, CameraMotionCarriesAPointFixedInTheBaseBetweenTheTwoCameraFrames) {
  const auto arm = kinematics::rx90_model();
  JointMotion motion(arm, kMount);
  const JointVector q0 = joints(0, -0.88, -1.77, 0, -0.49, 0);
  const JointVector v = joints(1.25, 0.5, 0.5, 0.5, -0.75, 1.0);  // rad/s, for 40 ms
  const JointVector q1 = q0 + 0.04 * v;
  ASSERT_TRUE(motion.observe(0, q0, v));
  ASSERT_TRUE(motion.observe(20 * kMs, q0 + 0.02 * v, v));
  ASSERT_TRUE(motion.observe(40 * kMs, q1, v));
  const auto m = motion.camera_motion(0, 40 * kMs);
  ASSERT_TRUE(m);
  auto base_from_camera = [&](const JointVector& q) {
    return arm.base_from_flange(q) * kMount.inverse();
  };
  const Eigen::Vector3d p_base(0.6, 0.1, 0.05);
  const Eigen::Vector3d seen_then = base_from_camera(q0).inverse() * p_base;
  const Eigen::Vector3d seen_now = base_from_camera(q1).inverse() * p_base;
  EXPECT_LT((*m * seen_then - seen_now).norm(), 1e-12);
  EXPECT_TRUE(motion.camera_motion(0, 0)->isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_LT((*motion.camera_motion(40 * kMs, 0) * seen_now - seen_then).norm(), 1e-12) << "back";
  EXPECT_FALSE(motion.camera_motion(-1, 40 * kMs));
  EXPECT_THROW(JointMotion(arm, kMount, {.history_ns = 0}), std::invalid_argument);
}

// At rest the encoders' noise is not motion: the change comes from the reported velocities.
TEST(JointMotion, EncoderNoiseAtRestPredictsNoMotion) {
  JointMotion motion(kinematics::rx90_model(), kMount);
  const JointVector q0 = joints(0, -0.88, -1.77, 0, -0.49, 0);
  for (int i = 0; i < 20; ++i) {
    const JointVector noise = 1e-5 * (i % 2 ? 1.0 : -1.0) * JointVector::Ones();
    ASSERT_TRUE(motion.observe(i * 4 * kMs, q0 + noise, JointVector::Zero()));
  }
  const auto m = motion.camera_motion(10 * kMs, 50 * kMs);
  ASSERT_TRUE(m);
  EXPECT_TRUE(m->isApprox(Eigen::Isometry3d::Identity(), 1e-15));
}

// The camera jumps 45 px to one side and back on alternate frames (a jerky motion the constant
// velocity cannot follow), the part still: with the motion source each frame starts on the edges.
struct Jerky {
  static Eigen::Isometry3d truth(int frame) {
    const double dx = (frame % 2 == 0 ? 0.0 : 1.0) * 45 * kTruth.translation().z() / 800.0;
    return Eigen::Translation3d(dx, 0, 0) * kTruth;
  }
  static int64_t stamp(int frame) { return 1'000 * kMs + frame * 40 * kMs; }
  static int frame_at(int64_t stamp_ns) {  // the still frames before 0 are at frame 0's pose
    return std::max(0, static_cast<int>((stamp_ns - stamp(0)) / (40 * kMs)));
  }

  // Frames 0-3 still (to reach TRACKING), then jerky; the number of TRACKING frames among the
  // jerky ones and the worst error of those.
  static std::pair<int, double> run(bool with_motion_source) {
    const CameraModel camera{CameraIntrinsics{}};
    auto visibility = std::make_shared<BoxVisibility>();
    EdgeTracker tracker(visibility, camera);
    if (with_motion_source) {
      tracker.set_motion_source([](int64_t from, int64_t to) -> std::optional<Eigen::Isometry3d> {
        return truth(frame_at(to)) * truth(frame_at(from)).inverse();
      });
    }
    tracker.initialise(kTruth);
    for (int f = 0; f < 4; ++f)
      tracker.track(visibility->box.render(camera, kTruth), stamp(f) - 4 * 40 * kMs);
    int tracking = 0;
    double worst_mm = 0;
    for (int f = 0; f < 10; ++f) {
      const TrackResult r = tracker.track(visibility->box.render(camera, truth(f)), stamp(f));
      if (r.status != TrackStatus::kTracking) continue;
      ++tracking;
      worst_mm = std::max(
          worst_mm, 1e3 * (r.camera_from_object.translation() - truth(f).translation()).norm());
      EXPECT_EQ(r.prediction, with_motion_source ? Prediction::kMotionSource : r.prediction);
    }
    return {tracking, worst_mm};
  }
};

TEST(TrackerMotionSource, AJerkyCameraIsFollowedWhenTheJointsSayWhereItWent) {
  const auto [tracking, worst_mm] = Jerky::run(true);
  EXPECT_EQ(tracking, 10);
  EXPECT_LT(worst_mm, 0.2);
  // The same frames without the motion source: the check that this test can fail.
  const auto [tracking_without, worst_without_mm] = Jerky::run(false);
  EXPECT_TRUE(tracking_without < 10 || worst_without_mm > 1.0)
      << tracking_without << " TRACKING frames, worst " << worst_without_mm << " mm";
}

}  // namespace
}  // namespace vigor::edge_tracker
