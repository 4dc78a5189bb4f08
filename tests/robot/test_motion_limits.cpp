#include <gtest/gtest.h>

#include "vigor/kinematics/motion_limits.hpp"

namespace vigor::kinematics {
namespace {

JointVector vec(double a, double b, double c, double d, double e, double f) {
  JointVector v;
  v << a, b, c, d, e, f;
  return v;
}

TEST(MotionLimits, SaturationKeepsDirection) {
  const JointVector limit = JointVector::Constant(1.0);
  const JointVector v = vec(4, -2, 1, 0, 0, 0.5);
  const JointVector s = saturate(v, limit);
  EXPECT_NEAR(s.cwiseAbs().maxCoeff(), 1.0, 1e-12);
  EXPECT_NEAR(s.normalized().dot(v.normalized()), 1.0, 1e-12);
  EXPECT_EQ(saturate(0.5 * limit, limit), 0.5 * limit);  // within limits: untouched
}

TEST(MotionLimits, LimitChangeScalesTheStep) {
  const JointVector now = JointVector::Zero();
  const JointVector target = vec(1, 0.5, 0, 0, 0, 0);
  const JointVector next = limit_change(now, target, JointVector::Constant(0.1));
  EXPECT_NEAR(next[0], 0.1, 1e-12);
  EXPECT_NEAR(next[1], 0.05, 1e-12);
  EXPECT_EQ(limit_change(now, 0.01 * target, JointVector::Constant(0.1)), 0.01 * target);
}

TEST(MotionLimits, StopRampReachesZeroWithinTheDeceleration) {
  const JointVector v0 = vec(2, -1, 0, 0, 0, 0);
  const JointVector decel = JointVector::Constant(4.0);
  const StopRamp ramp(v0, decel);
  EXPECT_NEAR(ramp.duration(), 0.5, 1e-12);
  EXPECT_EQ(ramp.velocity(0.0), v0);
  EXPECT_NEAR(ramp.velocity(0.25)[0], 1.0, 1e-12);
  EXPECT_NEAR(ramp.velocity(0.25)[1], -0.5, 1e-12);
  EXPECT_EQ(ramp.velocity(0.5), JointVector::Zero());
}

TEST(MotionLimits, TrapezoidIsSynchronisedAndWithinLimits) {
  const JointVector start = vec(0, 0, 0, 0, 0, 0), goal = vec(1, -0.5, 0.2, 0, 0, 2);
  const JointVector vmax = JointVector::Constant(0.5), amax = JointVector::Constant(1.0);
  const JointTrapezoid move(start, goal, vmax, amax);
  ASSERT_GT(move.duration(), 0);
  EXPECT_LT((move.position(move.duration()) - goal).norm(), 1e-12);
  EXPECT_LT(move.position(0).norm(), 1e-12);
  const double dt = 1e-3;
  JointVector previous = move.velocity(0);
  for (double t = 0; t <= move.duration(); t += dt) {
    const JointVector v = move.velocity(t);
    EXPECT_LE(v.cwiseAbs().maxCoeff(), 0.5 + 1e-9);
    EXPECT_LE(((v - previous) / dt).cwiseAbs().maxCoeff(), 1.0 + 1e-6);
    // Straight line: the velocity is parallel to goal - start.
    if (v.norm() > 0) {
      EXPECT_NEAR(v.normalized().dot((goal - start).normalized()), 1.0, 1e-9);
    }
    previous = v;
  }
  // Joint 6 has the longest travel (2 rad): it alone reaches the speed limit.
  EXPECT_NEAR(move.velocity(0.5 * move.duration())[5], 0.5, 1e-9);
  // Short move: triangular profile, never exceeds the speed limit.
  const JointTrapezoid hop(start, 0.01 * goal, vmax, amax);
  EXPECT_LT(hop.velocity(0.5 * hop.duration()).cwiseAbs().maxCoeff(), 0.5);
  EXPECT_LT((hop.position(hop.duration()) - 0.01 * goal).norm(), 1e-12);
  // No move.
  EXPECT_EQ(JointTrapezoid(goal, goal, vmax, amax).duration(), 0);
}

}  // namespace
}  // namespace vigor::kinematics
