// Forward kinematics of the RX90 against poses computed by hand, against an independent product
// of modified-DH matrices, and the Jacobians against finite differences of FK.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "vigor/kinematics/rx90.hpp"

namespace vigor::kinematics {
namespace {

JointVector joints_deg(double a, double b, double c, double d, double e, double f) {
  JointVector q;
  q << deg(a), deg(b), deg(c), deg(d), deg(e), deg(f);
  return q;
}

void expect_pose(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  EXPECT_LT((T.translation() - p).norm(), 1e-12) << T.translation().transpose();
  EXPECT_LT((T.linear() - R).norm(), 1e-12) << "\n" << T.linear();
}

// Staubli zero: everything straight up, flange frame parallel to the base.
TEST(Rx90Kinematics, ZeroIsArmStraightUp) {
  const ArmModel arm = rx90_model();
  expect_pose(arm.base_from_flange(JointVector::Zero()), {0, 0, 0.42 + 0.45 + 0.45 + 0.085},
              Eigen::Matrix3d::Identity());
}

// q2 = -90 deg folds the whole arm forward along +x; the flange z axis then points along +x and
// its x axis down (worked by hand from the DH product in rx90.hpp).
TEST(Rx90Kinematics, ShoulderMinus90StretchesArmAlongX) {
  const ArmModel arm = rx90_model();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, 0, -1);
  R.col(1) = Eigen::Vector3d(0, 1, 0);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  expect_pose(arm.base_from_flange(joints_deg(0, -90, 0, 0, 0, 0)), {0.985, 0, 0.42}, R);
  // Joint 1 at +90 deg turns the same pose about the vertical axis onto +y.
  const Eigen::Matrix3d Rz90 = Eigen::AngleAxisd(deg(90), Eigen::Vector3d::UnitZ()).matrix();
  expect_pose(arm.base_from_flange(joints_deg(90, -90, 0, 0, 0, 0)), {0, 0.985, 0.42}, Rz90 * R);
}

// q3 = +90 deg with the upper arm vertical: forearm horizontal, pointing to -x.
TEST(Rx90Kinematics, ElbowPlus90PointsForearmBackwards) {
  const ArmModel arm = rx90_model();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, 0, 1);
  R.col(1) = Eigen::Vector3d(0, 1, 0);
  R.col(2) = Eigen::Vector3d(-1, 0, 0);
  expect_pose(arm.base_from_flange(joints_deg(0, 0, 90, 0, 0, 0)), {-0.535, 0, 0.87}, R);
}

// The wrist joints 4 and 6 spin about the flange axis at zero: position unchanged.
TEST(Rx90Kinematics, WristRollKeepsFlangePosition) {
  const ArmModel arm = rx90_model();
  const auto T = arm.base_from_flange(joints_deg(0, 0, 0, 30, 0, 45));
  EXPECT_LT((T.translation() - Eigen::Vector3d(0, 0, 1.405)).norm(), 1e-12);
  const Eigen::Matrix3d Rz75 = Eigen::AngleAxisd(deg(75), Eigen::Vector3d::UnitZ()).matrix();
  EXPECT_LT((T.linear() - Rz75).norm(), 1e-12);
}

// Independent product of Craig's link transforms Rx(alpha) Tx(a) Rz(theta) Tz(d).
Eigen::Isometry3d craig_product(const ArmDescription& arm, const JointVector& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < kJointCount; ++i) {
    const auto& r = arm.rows[i];
    T = T * Eigen::AngleAxisd(r.alpha_prev, Eigen::Vector3d::UnitX()) *
        Eigen::Translation3d(r.a_prev, 0, 0) *
        Eigen::AngleAxisd(q[i] + r.zero_offset, Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(0, 0, r.d);
  }
  return T * Eigen::Translation3d(0, 0, arm.flange_offset);
}

TEST(Rx90Kinematics, KdlChainMatchesModifiedDhProduct) {
  const ArmModel arm = rx90_model();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    JointVector q;
    for (int i = 0; i < kJointCount; ++i) q[i] = 3.0 * u(rng);
    const auto kdl = arm.base_from_flange(q);
    const auto ref = craig_product(arm.description(), q);
    ASSERT_LT((kdl.matrix() - ref.matrix()).norm(), 1e-12) << q.transpose();
  }
}

Eigen::Vector3d vee_so3(const Eigen::Matrix3d& W) {
  return {0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1))};
}

TEST(Rx90Kinematics, JacobiansMatchFiniteDifferences) {
  const ArmModel arm = rx90_model();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    JointVector q;
    for (int i = 0; i < kJointCount; ++i) q[i] = 2.0 * u(rng);
    const Jacobian Jb = arm.jacobian_base(q);
    const Jacobian Jf = arm.jacobian_flange(q);
    const Eigen::Isometry3d T = arm.base_from_flange(q);
    for (int i = 0; i < kJointCount; ++i) {
      JointVector qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::Isometry3d Tp = arm.base_from_flange(qp), Tm = arm.base_from_flange(qm);
      const Eigen::Matrix4d dT = (Tp.matrix() - Tm.matrix()) / (2 * h);
      // Base frame: v = dp/dq, w = vee(dR R^T).
      Twist base;
      base << dT.block<3, 1>(0, 3), vee_so3(dT.block<3, 3>(0, 0) * T.linear().transpose());
      // Flange (body) frame: hat(twist) = T^-1 dT.
      const Eigen::Matrix4d body_hat = T.matrix().inverse() * dT;
      Twist body;
      body << body_hat.block<3, 1>(0, 3), vee_so3(body_hat.block<3, 3>(0, 0));
      EXPECT_LT((Jb.col(i) - base).norm(), 1e-7) << "joint " << i + 1;
      EXPECT_LT((Jf.col(i) - body).norm(), 1e-7) << "joint " << i + 1;
    }
  }
}

TEST(Rx90Kinematics, ReadyPosePointsTheToolDown) {
  const ArmModel arm = rx90_model();
  const auto T = arm.base_from_flange(rx90_ready_joints());
  EXPECT_NEAR(T.linear().col(2).z(), -1.0, 1e-12);
  // Upper arm 25 deg forward of vertical, forearm 25 + 110 = 135 deg from vertical, flange below.
  const Eigen::Vector3d p(0.45 * std::sin(deg(25)) + 0.45 * std::sin(deg(135)), 0,
                          0.42 + 0.45 * std::cos(deg(25)) + 0.45 * std::cos(deg(135)) - 0.085);
  EXPECT_LT((T.translation() - p).norm(), 1e-12) << T.translation().transpose();
}

TEST(Rx90Kinematics, ConditionNumberFlagsSingularities) {
  const ArmModel arm = rx90_model();
  // Staubli zero: arm straight and wrist straight (q5 = 0): singular.
  EXPECT_GT(condition_number(arm.jacobian_base(JointVector::Zero())), 1e6);
  // Wrist singularity alone (q5 = 0) with the arm bent.
  EXPECT_GT(condition_number(arm.jacobian_base(joints_deg(0, -30, 120, 0, 0, 0))), 1e6);
  const double ready = condition_number(arm.jacobian_base(rx90_ready_joints()));
  EXPECT_LT(ready, 17.0) << "the ready pose must be clear of the singularity guard";
  // Same singular values in the base and flange frames.
  EXPECT_NEAR(condition_number(arm.jacobian_flange(rx90_ready_joints())), ready, 1e-9);
}

TEST(Rx90Kinematics, NominalLimits) {
  const ArmModel arm = rx90_model();
  const auto& L = arm.limits();
  EXPECT_NEAR(L.upper[1], deg(137.5), 1e-12);
  EXPECT_NEAR(L.lower[4], deg(-105), 1e-12);
  EXPECT_NEAR(L.upper[4], deg(120), 1e-12);
  EXPECT_NEAR(L.max_speed[5], deg(1125), 1e-12);
  EXPECT_TRUE(arm.within_limits(rx90_ready_joints()));
  EXPECT_FALSE(arm.within_limits(joints_deg(161, 0, 0, 0, 0, 0)));
}

TEST(Rx90Kinematics, RejectsBadDescription) {
  ArmDescription d = rx90_description();
  d.limits.lower[2] = d.limits.upper[2];
  EXPECT_THROW(ArmModel{d}, std::invalid_argument);
  d = rx90_description();
  d.rows[3].d = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ArmModel{d}, std::invalid_argument);
}

TEST(Rx90Kinematics, CopiesAreIndependent) {
  const ArmModel a = rx90_model();
  ArmModel b = a;
  const JointVector q = rx90_ready_joints();
  EXPECT_LT((a.base_from_flange(q).matrix() - b.base_from_flange(q).matrix()).norm(), 1e-15);
}

}  // namespace
}  // namespace vigor::kinematics
