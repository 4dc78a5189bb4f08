// Screw -> joint velocities: the adjoint against finite motions, the damped least squares against
// KDL's own wdls solver (and its +100 return code near a singularity).
#include <gtest/gtest.h>

#include <kdl/chainiksolvervel_wdls.hpp>

#include "vigor/robot_gateway/screw_mapper.hpp"
#include "vigor/geometry/se3.hpp"
#include "vigor/kinematics/rx90.hpp"

namespace vigor::robot_gateway {
namespace {

using kinematics::deg;

Eigen::Isometry3d mount() {
  return geometry::from_translation_rotvec({0.01, 0.08, -0.05}, {0.1, -0.2, 0.3});
}

JointVector joints_deg(double a, double b, double c, double d, double e, double f) {
  JointVector q;
  q << deg(a), deg(b), deg(c), deg(d), deg(e), deg(f);
  return q;
}

JointVector joints_from_deg_for_spatial() { return joints_deg(10, -20, 110, 15, 40, -30); }

TEST(ScrewMapper, AdjointDescribesTheSameRigidMotion) {
  const ScrewMapper mapper(kinematics::rx90_model(), mount(), 0.05, 0.05);
  Twist vc;
  vc << 0.02, -0.01, 0.03, 0.2, -0.1, 0.05;
  const Twist vf = mapper.flange_twist_from_camera(vc);
  // base_from_flange moved by the flange's body twist must equal base_from_camera moved by the
  // camera's body twist, seen through the rigid mount.
  const Eigen::Isometry3d base_from_flange =
      kinematics::rx90_model().base_from_flange(kinematics::rx90_ready_joints());
  const Eigen::Isometry3d base_from_camera = base_from_flange * mount().inverse();
  const double t = 0.3;
  const Eigen::Isometry3d flange_moved = base_from_flange * geometry::se3_exp(vf * t);
  const Eigen::Isometry3d camera_moved = base_from_camera * geometry::se3_exp(vc * t);
  EXPECT_LT(((flange_moved * mount().inverse()).matrix() - camera_moved.matrix()).norm(), 1e-12);
  // And the adjoint is not the identity here (the test would not notice a missing transform).
  EXPECT_GT((vf - vc).norm(), 1e-3);
}

TEST(ScrewMapper, JointVelocitiesReproduceTheCameraTwist) {
  const auto arm = kinematics::rx90_model();
  const ScrewMapper mapper(arm, mount(), 0.05, 0.05);
  const JointVector q = kinematics::rx90_ready_joints();
  Twist vc;
  vc << 0.01, 0.02, -0.015, 0.05, -0.02, 0.1;
  const DlsSolution sol = mapper.joints_from_camera_twist(q, vc);
  EXPECT_EQ(sol.lambda, 0.0);  // far from singular: an exact solve
  EXPECT_LT(sol.condition, 17.0);
  // Move the joints a little and measure the camera's body twist by finite differences.
  const double h = 1e-6;
  const Eigen::Isometry3d c0 = arm.base_from_flange(q) * mount().inverse();
  const Eigen::Isometry3d c1 = arm.base_from_flange(q + sol.qdot * h) * mount().inverse();
  const Twist measured = geometry::se3_log(c0.inverse() * c1) / h;
  EXPECT_LT((measured - vc).norm(), 1e-6) << measured.transpose();
}

TEST(ScrewMapper, MatchesKdlWdlsAwayFromSingularities) {
  const auto arm = kinematics::rx90_model();
  const ScrewMapper mapper(arm, Eigen::Isometry3d::Identity(), 0.05, 0.05);
  KDL::ChainIkSolverVel_wdls wdls(arm.kdl_chain(), 0.05);
  wdls.setLambda(0.05);
  const JointVector q = joints_deg(10, -20, -100, 30, -50, 20);
  Twist base;
  base << 0.05, -0.02, 0.01, 0.1, 0.0, -0.2;
  KDL::JntArray qk(6), qdot(6);
  qk.data = q;
  const int rc = wdls.CartToJnt(
      qk,
      KDL::Twist(KDL::Vector(base[0], base[1], base[2]), KDL::Vector(base[3], base[4], base[5])),
      qdot);
  EXPECT_EQ(rc, 0);
  const DlsSolution ours = mapper.joints_from_base_twist(q, base);
  EXPECT_LT((ours.qdot - qdot.data).norm(), 1e-9);
}

TEST(ScrewMapper, DampsNearASingularityWhereKdlReturnsPlus100) {
  const auto arm = kinematics::rx90_model();
  const ScrewMapper mapper(arm, Eigen::Isometry3d::Identity(), 0.05, 0.05);
  const JointVector q = joints_deg(0, -25, -110, 0, -0.01, 0);  // wrist almost straight
  Twist base;
  base << 0, 0, 0, 0.1, 0.1, 0;
  KDL::ChainIkSolverVel_wdls wdls(arm.kdl_chain(), 0.05);
  wdls.setLambda(0.05);
  KDL::JntArray qk(6), qdot(6);
  qk.data = q;
  const int rc =
      wdls.CartToJnt(qk, KDL::Twist(KDL::Vector(0, 0, 0), KDL::Vector(0.1, 0.1, 0)), qdot);
  // The trap: the singular case is a POSITIVE return code, so `rc < 0` calls it a success.
  EXPECT_EQ(rc, +KDL::ChainIkSolverVel_wdls::E_CONVERGE_PINV_SINGULAR);  // +100
  EXPECT_FALSE(rc < 0);
  const DlsSolution ours = mapper.joints_from_base_twist(q, base);
  EXPECT_GT(ours.lambda, 0.0);
  EXPECT_GT(ours.condition, 1000.0);
  EXPECT_LT(ours.qdot.norm(), 10.0);  // bounded, where a plain inverse explodes
  const JointVector plain = arm.jacobian_base(q).inverse() * base;
  EXPECT_GT(plain.norm(), 100.0);
  EXPECT_LT((ours.qdot - qdot.data).norm(), 1e-6 * std::max(1.0, ours.qdot.norm()));
}

// Paper §3.2: the fixed-stereo servo's screw [V_R Omega_R] moves every point p of the effector at
// V_R + Omega_R x p (base axes): over a step the flange must move as exp(xi^ dt) T.
TEST(ScrewMapper, SpatialTwistMovesTheFlangeAsItsExponential) {
  const auto arm = kinematics::rx90_model();
  const ScrewMapper mapper(arm, mount(), 0.05, 0.05);
  const JointVector q = joints_from_deg_for_spatial();
  Twist xi;
  xi << 0.03, -0.02, 0.01, 0.1, -0.05, 0.2;
  const DlsSolution sol = mapper.joints_from_spatial_twist(q, xi);
  ASSERT_EQ(sol.lambda, 0.0);
  const double dt = 1e-6;
  const Eigen::Isometry3d T0 = arm.base_from_flange(q);
  const Eigen::Isometry3d T1 = arm.base_from_flange(q + sol.qdot * dt);
  const Eigen::Isometry3d expected = geometry::se3_exp(xi * dt) * T0;
  EXPECT_LT((T1.matrix() - expected.matrix()).norm() / dt, 1e-5);
  // The flange origin's velocity is not V_R here (it is 0.6 m from the base origin): a mapper
  // that took V_R for the flange's velocity would fail the check above.
  EXPECT_GT((mapper.base_twist_from_spatial(q, xi) - xi).norm(), 0.05);
}

}  // namespace
}  // namespace vigor::robot_gateway
