// The control law of eqs. 13-15: signs proven by simulation, gain, clamp, convergence flag.
#include <gtest/gtest.h>

#include <random>

#include "vigor/pose_servo/pose_servo_law.hpp"

using namespace vigor::pose_servo;
using vigor::geometry::from_translation_rotvec;
using vigor::geometry::se3_exp;
using vigor::geometry::Vector6d;

namespace {
// The camera moves by its body twist for dt: world_from_camera' = world_from_camera exp(xi dt),
// so camera_from_object' = exp(-xi dt) camera_from_object.
Eigen::Isometry3d move_camera(const Eigen::Isometry3d& camera_from_object, const Vector6d& twist,
                              double dt) {
  return se3_exp(-twist * dt) * camera_from_object;
}
}  // namespace

TEST(PoseServoLaw, EveryStepReducesTheErrorFromRandomStartsIncludingLargeRotations) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PoseServoGains gains;
  gains.max_linear_m_s = 10;  // no clamp: this test is about the signs of the law
  gains.max_angular_rad_s = 10;
  const Eigen::Isometry3d target =
      from_translation_rotvec({0.01, -0.02, 0.30}, {0.1, -0.05, 0.02});
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    axis.normalize();
    const double angle = 0.05 + 2.9 * (trial / 49.0);  // up to 166 deg: past eq. 15's arcsine
    Eigen::Isometry3d pose =
        from_translation_rotvec({0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)}, angle * axis) *
        target;
    PoseError previous = pose_error(pose, target);
    for (int step = 0; step < 400; ++step) {
      const ServoCommand c = compute_command(pose, target, gains);
      pose = move_camera(pose, c.twist, 0.01);
      const PoseError now = pose_error(pose, target);
      ASSERT_LT(now.translation_m(), previous.translation_m() + 1e-12)
          << "trial " << trial << " step " << step;
      ASSERT_LT(now.rotation_rad(), previous.rotation_rad() + 1e-12)
          << "trial " << trial << " step " << step;
      previous = now;
    }
    EXPECT_LT(previous.translation_m(), 1e-3) << "trial " << trial;
    EXPECT_LT(previous.rotation_rad(), 1e-2) << "trial " << trial;
  }
}

TEST(PoseServoLaw, ErrorIsTheTargetCameraSeenFromTheCurrentCamera) {
  const Eigen::Isometry3d target = from_translation_rotvec({0, 0, 0.3}, {0, 0, 0});
  // Current camera 2 cm to the left (-x) of the target camera: the object appears 2 cm further
  // right, and the target camera lies at +2 cm along x in current-camera coordinates.
  const Eigen::Isometry3d current = from_translation_rotvec({0.02, 0, 0.3}, {0, 0, 0});
  const PoseError e = pose_error(current, target);
  EXPECT_NEAR(e.translation.x(), 0.02, 1e-12);
  EXPECT_NEAR(e.translation.y(), 0.0, 1e-12);
  EXPECT_NEAR(e.rotation.norm(), 0.0, 1e-12);
  // A rotation error past 90 degrees comes out whole (the arcsine of eq. 15 would give 60).
  const Eigen::Isometry3d turned = from_translation_rotvec({0, 0, 0}, {0, 2.0944, 0}) * target;
  EXPECT_NEAR(pose_error(turned, target).rotation_rad(), 2.0944, 1e-9);
}

TEST(PoseServoLaw, ClampKeepsTheDirectionOfTheScrew) {
  Vector6d twist;
  twist << 0.3, -0.4, 0.0, 0.1, 0.2, -0.2;  // |v| = 0.5, |w| = 0.3
  bool saturated = false;
  const Vector6d out = saturate(twist, 0.1, 1.0, &saturated);
  EXPECT_TRUE(saturated);
  EXPECT_NEAR(out.head<3>().norm(), 0.1, 1e-12);
  EXPECT_NEAR((out.normalized() - twist.normalized()).norm(), 0.0, 1e-12);
  const Vector6d out2 = saturate(twist, 1.0, 0.15, &saturated);
  EXPECT_TRUE(saturated);
  EXPECT_NEAR(out2.tail<3>().norm(), 0.15, 1e-12);
  EXPECT_NEAR((out2.normalized() - twist.normalized()).norm(), 0.0, 1e-12);
  saturate(twist * 0.01, 1.0, 1.0, &saturated);
  EXPECT_FALSE(saturated);
}

TEST(PoseServoLaw, GainIsDampedNearTheGoalAndQuickerFarFromIt) {
  PoseServoGains g;
  PoseError small, large;
  small.translation = {0.0001, 0, 0};
  large.translation = {0.05, 0, 0};
  EXPECT_NEAR(magnitude_gain(PoseError{}, g), g.gain_near, 1e-12);
  EXPECT_LT(magnitude_gain(small, g), magnitude_gain(large, g));
  EXPECT_LE(magnitude_gain(large, g), g.gain_far);
  EXPECT_GT(magnitude_gain(large, g), 0.95 * g.gain_far);
}

TEST(PoseServoLaw, CommandRespectsTheClampAndReportsConvergence) {
  PoseServoGains g;
  const Eigen::Isometry3d target = from_translation_rotvec({0, 0, 0.3}, {0, 0, 0});
  const auto far = compute_command(from_translation_rotvec({0.2, 0, 0.3}, {0, 0.5, 0}), target, g);
  EXPECT_TRUE(far.saturated);
  EXPECT_FALSE(far.converged);
  EXPECT_LE(far.twist.head<3>().norm(), g.max_linear_m_s + 1e-12);
  EXPECT_LE(far.twist.tail<3>().norm(), g.max_angular_rad_s + 1e-12);
  const auto near =
      compute_command(from_translation_rotvec({0.00005, 0, 0.3}, {0, 0.0001, 0}), target, g);
  EXPECT_TRUE(near.converged);
  EXPECT_FALSE(near.saturated);
}
