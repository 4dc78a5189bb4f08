// The teach window: the target is the mean of the recent TRACKING poses, refused while too few
// poses have arrived or while they spread (the robot moves).
#include <gtest/gtest.h>

#include <random>

#include "vigor/geometry/se3.hpp"
#include "vigor/pose_servo/teach_window.hpp"

namespace vigor::pose_servo {
namespace {

Eigen::Isometry3d pose_at(double x, double y, double z, double rx = 0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = geometry::so3_exp(Eigen::Vector3d(rx, 0, 0));
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

TEST(TeachWindow, TeachesTheMeanOfNoisyStillPoses) {
  TeachWindow window({});
  std::mt19937 rng(3);
  std::normal_distribution<double> noise_m(0, 3e-5), noise_rad(0, 1e-4);
  const Eigen::Isometry3d truth = pose_at(0.01, -0.02, 0.36, 0.05);
  double single_frame_error = 0;
  for (int i = 0; i < 200; ++i) {
    Eigen::Isometry3d p = truth;
    p.translation() += Eigen::Vector3d(noise_m(rng), noise_m(rng), noise_m(rng));
    p.linear() = geometry::so3_exp(Eigen::Vector3d(noise_rad(rng), 0, 0)) * p.linear();
    single_frame_error =
        std::max(single_frame_error, (p.translation() - truth.translation()).norm());
    window.add(p);
  }
  EXPECT_EQ(window.size(), 50);  // the default window
  const TeachOutcome t = window.teach();
  ASSERT_TRUE(t.target) << t.refusal;
  EXPECT_EQ(t.frames, 50);
  // The mean of 50 poses: about 1/7 of one pose's noise (3e-5 m per axis).
  EXPECT_LT((t.target->translation() - truth.translation()).norm(), 2.5e-5);
  EXPECT_LT(geometry::so3_log(t.target->linear() * truth.linear().transpose()).norm(), 5e-5);
  EXPECT_GT(single_frame_error, 5e-5);  // the noise was there to average
  EXPECT_NEAR(t.spread.rms_translation_m, std::sqrt(3.0) * 3e-5, 1e-5);
}

TEST(TeachWindow, RefusesTooFewPosesAndStartsAgainAfterALoss) {
  TeachWindow window({});
  for (int i = 0; i < 9; ++i) window.add(pose_at(0, 0, 0.36));
  TeachOutcome t = window.teach();
  EXPECT_FALSE(t.target);
  EXPECT_NE(t.refusal.find("9 TRACKING poses"), std::string::npos) << t.refusal;
  window.add(pose_at(0, 0, 0.36));
  EXPECT_TRUE(window.teach().target);
  window.clear();
  EXPECT_FALSE(window.teach().target);
}

TEST(TeachWindow, RefusesWhileTheRobotMoves) {
  TeachWindow window({});
  // 2 mm/s for 2 s at 25 Hz: the window's poses spread by 1.2 mm rms.
  for (int i = 0; i < 50; ++i) window.add(pose_at(i * 0.002 / 25, 0, 0.36));
  const TeachOutcome t = window.teach();
  EXPECT_FALSE(t.target);
  EXPECT_NE(t.refusal.find("hold the robot still"), std::string::npos) << t.refusal;
  // Rotation alone also counts: 0.2 deg/s.
  TeachWindow turning({});
  for (int i = 0; i < 50; ++i) turning.add(pose_at(0, 0, 0.36, i * 0.0035 / 25));
  EXPECT_FALSE(turning.teach().target);
}

TEST(TeachWindow, RejectsAnInconsistentConfig) {
  EXPECT_THROW(TeachWindow({0, 1, 1e-3, 1e-3}), std::invalid_argument);
  EXPECT_THROW(TeachWindow({10, 20, 1e-3, 1e-3}), std::invalid_argument);
  EXPECT_THROW(TeachWindow({10, 5, 0, 1e-3}), std::invalid_argument);
}

}  // namespace
}  // namespace vigor::pose_servo
