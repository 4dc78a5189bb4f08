#pragma once
// Velocity screw -> joint velocities (paper §2.4: the servo sends the camera's velocity; only the
// gateway knows the arm).
//
//   camera body twist V_c  --Ad(flange_from_camera)-->  flange body twist V_f
//   V_f = J_flange(q) qdot   solved by damped least squares:
//   qdot = sum_i sigma_i / (sigma_i^2 + lambda_i^2) (u_i . V_f) v_i        (J = U S V^T)
//   lambda_i^2 = lambda^2 for sigma_i < epsilon, else 0
//   lambda^2   = lambda_max^2 (1 - (sigma_min / epsilon)^2) when sigma_min < epsilon, else 0
// (variable damping, Nakamura & Hanafusa / Chiaverini, applied to the small singular values
// only: exact away from singularities, bounded near them). This is what KDL's
// ChainIkSolverVel_wdls computes with setLambda(lambda_max) and eps = epsilon (test_screw_mapper
// checks they agree); KDL signals the damped case by returning E_CONVERGE_PINV_SINGULAR = +100,
// which a `< 0` test misses. We solve on KDL's Jacobian ourselves so that the damping and the
// condition number (from the same SVD) are explicit, and the Jacobian can be the flange one.

#include <Eigen/Geometry>

#include "vigor/kinematics/arm_model.hpp"

namespace vigor::robot_gateway {

using kinematics::JointVector;
using kinematics::Twist;

struct DlsSolution {
  JointVector qdot = JointVector::Zero();
  double condition = 0;  // sigma_max / sigma_min of J
  double sigma_min = 0;
  double lambda = 0;  // damping used (0: exact solve)
};

DlsSolution damped_least_squares(const kinematics::Jacobian& J, const Twist& twist, double epsilon,
                                 double lambda_max);

class ScrewMapper {
 public:
  ScrewMapper(kinematics::ArmModel arm, const Eigen::Isometry3d& camera_from_flange,
              double dls_epsilon, double dls_lambda_max);

  // V_f = Ad(flange_from_camera) V_c: the same rigid motion seen from the flange frame.
  Twist flange_twist_from_camera(const Twist& camera_twist) const;

  DlsSolution joints_from_camera_twist(const JointVector& q, const Twist& camera_twist) const;
  DlsSolution joints_from_flange_twist(const JointVector& q, const Twist& flange_twist) const;
  // A flange twist expressed in the base frame (Cartesian jog): (v of the flange origin, w),
  // base axes.
  DlsSolution joints_from_base_twist(const JointVector& q, const Twist& base_twist) const;
  // The spatial twist of paper §3.2, [V_R Omega_R]: w and the velocity of the point at the base
  // origin, both in base axes (what the fixed-stereo servo sends, frame id "base"). A point p of
  // the flange moves at V_R + w x p, so the flange origin o at V_R + w x o; then as above. Over a
  // step dt the flange moves as base_from_flange' = exp(xi^ dt) base_from_flange.
  Twist base_twist_from_spatial(const JointVector& q, const Twist& spatial_twist) const;
  DlsSolution joints_from_spatial_twist(const JointVector& q, const Twist& spatial_twist) const;

  double condition(const JointVector& q) const;
  const kinematics::ArmModel& arm() const { return arm_; }

 private:
  kinematics::ArmModel arm_;
  Eigen::Matrix<double, 6, 6> adjoint_flange_from_camera_;
  double epsilon_, lambda_max_;
};

}  // namespace vigor::robot_gateway
