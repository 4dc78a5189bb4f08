// Each motion guard alone (the others switched off), each test failing if that guard's code
// were deleted.
#include <gtest/gtest.h>

#include "vigor/robot_gateway/motion_guards.hpp"
#include "vigor/kinematics/rx90.hpp"

namespace vigor::robot_gateway {
namespace {

using kinematics::deg;

MotionGuardConfig only(bool velocity, bool acceleration, bool joint_limits, bool singularity) {
  const auto rx90 = kinematics::rx90_description();
  MotionGuardConfig c;
  c.max_speed = rx90.limits.max_speed * 0.5;
  c.acceleration = JointVector::Constant(4.0);
  c.joint_limits.limits = rx90.limits;
  c.joint_limits.limits.max_speed = c.max_speed;
  c.joint_limits.deceleration = c.acceleration;
  c.joint_limits.slow_margin = 0.25;
  c.joint_limits.halt_margin = 0.05;
  c.on = {velocity, acceleration, joint_limits, singularity};
  return c;
}

GuardInputs at_rest(const JointVector& desired) {
  GuardInputs in;
  in.desired = desired;
  in.q = kinematics::rx90_ready_joints();
  in.previous = JointVector::Zero();
  in.dt = 0.004;
  return in;
}

TEST(MotionGuards, OverSpeedIsSaturatedWithDirectionKept) {
  const auto c = only(true, false, false, false);
  JointVector desired;
  desired << 10, -5, 2, 0, 1, 0;  // joint 1 far above its 178 deg/s (half of 356)
  const GuardedVelocity g = apply_motion_guards(at_rest(desired), c);
  EXPECT_TRUE(g.active_limits & limit::kVelocity);
  EXPECT_NEAR(g.qdot[0], c.max_speed[0], 1e-12);
  EXPECT_NEAR(g.qdot.normalized().dot(desired.normalized()), 1.0, 1e-12);
  EXPECT_LE((g.qdot.cwiseAbs() - c.max_speed).maxCoeff(), 1e-12);
}

TEST(MotionGuards, AccelerationLimitsTheChangeKeepingItsDirection) {
  const auto c = only(false, true, false, false);
  JointVector desired;
  desired << 1, 0.5, 0, 0, 0, 0;
  const GuardedVelocity g = apply_motion_guards(at_rest(desired), c);
  EXPECT_TRUE(g.active_limits & limit::kAcceleration);
  EXPECT_NEAR(g.qdot[0], 4.0 * 0.004, 1e-12);
  EXPECT_NEAR(g.qdot[1], 2.0 * 0.004, 1e-12);
}

TEST(MotionGuards, JointLimitApproachSlowsThenHalts) {
  const auto c = only(false, false, true, false);
  // Drive joint 1 at 1 rad/s towards +160 deg from 140 deg, cycle by cycle.
  JointVector q = kinematics::rx90_ready_joints();
  q[0] = deg(140);
  JointVector desired = JointVector::Zero();
  desired[0] = 1.0;
  desired[1] = 0.1;  // another joint: must slow by the same factor (direction kept)
  bool slowed = false;
  double previous = 1.0;
  for (int i = 0; i < 2000; ++i) {
    GuardInputs in = at_rest(desired);
    in.q = q;
    const GuardedVelocity g = apply_motion_guards(in, c);
    if (g.qdot[0] > 0) {
      EXPECT_NEAR(g.qdot[1] / g.qdot[0], 0.1, 1e-9);
    }
    if (g.qdot[0] < 1.0) slowed = true;
    EXPECT_LE(g.qdot[0], previous + 1e-12);  // never speeds up again on the way in
    previous = g.qdot[0];
    q += g.qdot * in.dt;
  }
  EXPECT_TRUE(slowed);
  const double limit = kinematics::rx90_description().limits.upper[0];
  EXPECT_LE(q[0], limit - 0.05 + 1e-9);  // stops at the halt margin, not at the limit
  EXPECT_GT(q[0], limit - 0.06);
  GuardInputs in = at_rest(desired);
  in.q = q;
  EXPECT_EQ(apply_motion_guards(in, c).qdot[0], 0.0);
  EXPECT_TRUE(apply_motion_guards(in, c).active_limits & limit::kJointPosition);
  // Backing out is allowed.
  in.desired = -desired;
  EXPECT_LT(apply_motion_guards(in, c).qdot[0], 0.0);
}

TEST(MotionGuards, JointLimitScaleRespectsBrakingDistance) {
  auto c = only(false, false, true, false).joint_limits;
  JointVector q = kinematics::rx90_ready_joints();
  q[2] = c.limits.lower[2] + c.halt_margin + 0.01;  // 1 cm... 0.01 rad from the halt margin
  JointVector v = JointVector::Zero();
  v[2] = -2.0;
  const double s = joint_limit_scale(q, v, c);
  EXPECT_NEAR(s * 2.0, std::min(c.limits.max_speed[2] * 0.01 / 0.2, std::sqrt(2 * 4.0 * 0.01)),
              1e-12);
}

TEST(MotionGuards, BackstopNeverCrossesTheHaltMargin) {
  auto c = only(false, false, true, false).joint_limits;
  JointVector q = JointVector::Zero();
  q[3] = c.limits.upper[3] - c.halt_margin - 0.001;
  JointVector v = JointVector::Zero();
  v[3] = 1.0;  // 4 mm... 4 mrad per cycle, only 1 mrad of room
  EXPECT_NEAR(joint_limit_backstop(q, v, 0.004, c), 0.25, 1e-9);
}

TEST(MotionGuards, SingularityScaleDeceleratesThenHalts) {
  const SingularityGuardConfig c{17, 30, 2};
  EXPECT_EQ(singularity_scale(10, 11, c), 1.0);
  EXPECT_NEAR(singularity_scale(23.5, 24, c), 0.5, 1e-12);
  EXPECT_EQ(singularity_scale(30, 31, c), 0.0);
  EXPECT_EQ(singularity_scale(1e9, 2e9, c), 0.0);
  EXPECT_EQ(singularity_scale(std::numeric_limits<double>::infinity(), 1.0, c), 0.0);
  // Leaving: thresholds doubled (34, 60), so a halted arm can be driven out.
  EXPECT_EQ(singularity_scale(30, 29, c), 1.0);
  EXPECT_NEAR(singularity_scale(47, 46, c), 0.5, 1e-12);
}

TEST(MotionGuards, SingularityGuardActsOnCartesianMotionOnly) {
  const auto c = only(false, false, false, true);
  JointVector desired = JointVector::Constant(0.1);
  GuardInputs in = at_rest(desired);
  in.cartesian = true;
  in.condition_now = 25;
  in.condition_ahead = 26;
  GuardedVelocity g = apply_motion_guards(in, c);
  EXPECT_TRUE(g.active_limits & limit::kSingularity);
  EXPECT_NEAR(g.qdot[0], 0.1 * 5.0 / 13.0, 1e-12);
  in.condition_now = 31;
  in.condition_ahead = 32;
  EXPECT_EQ(apply_motion_guards(in, c).qdot, JointVector::Zero());
  in.cartesian = false;  // a joint jog through a singularity is harmless
  EXPECT_EQ(apply_motion_guards(in, c).qdot, desired);
}

TEST(MotionGuards, AllOffPassesTheCommandThrough) {
  const auto c = only(false, false, false, false);
  JointVector desired = JointVector::Constant(100.0);
  EXPECT_EQ(apply_motion_guards(at_rest(desired), c).qdot, desired);
}

}  // namespace
}  // namespace vigor::robot_gateway
