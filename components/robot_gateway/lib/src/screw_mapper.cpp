#include "vigor/robot_gateway/screw_mapper.hpp"

#include <Eigen/SVD>
#include <limits>

#include "vigor/geometry/se3.hpp"

namespace vigor::robot_gateway {

DlsSolution damped_least_squares(const kinematics::Jacobian& J, const Twist& twist, double epsilon,
                                 double lambda_max) {
  const Eigen::JacobiSVD<kinematics::Jacobian> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  DlsSolution out;
  out.sigma_min = s(s.size() - 1);
  out.condition =
      out.sigma_min > 0 ? s(0) / out.sigma_min : std::numeric_limits<double>::infinity();
  double lambda2 = 0;
  if (out.sigma_min < epsilon) {
    const double r = out.sigma_min / epsilon;
    lambda2 = lambda_max * lambda_max * (1.0 - r * r);
  }
  out.lambda = std::sqrt(lambda2);
  const Eigen::Matrix<double, 6, 1> projected = svd.matrixU().transpose() * twist;
  Eigen::Matrix<double, 6, 1> scaled;
  for (int i = 0; i < 6; ++i) {
    // Only the directions with a small singular value are damped; the others are solved exactly.
    const double denom = s(i) < epsilon ? s(i) * s(i) + lambda2 : s(i) * s(i);
    scaled(i) = denom > 0 ? s(i) / denom * projected(i) : 0.0;
  }
  out.qdot = svd.matrixV() * scaled;
  return out;
}

ScrewMapper::ScrewMapper(kinematics::ArmModel arm, const Eigen::Isometry3d& camera_from_flange,
                         double dls_epsilon, double dls_lambda_max)
    : arm_(std::move(arm)),
      adjoint_flange_from_camera_(geometry::adjoint(camera_from_flange.inverse())),
      epsilon_(dls_epsilon),
      lambda_max_(dls_lambda_max) {}

Twist ScrewMapper::flange_twist_from_camera(const Twist& camera_twist) const {
  return adjoint_flange_from_camera_ * camera_twist;
}

DlsSolution ScrewMapper::joints_from_camera_twist(const JointVector& q,
                                                  const Twist& camera_twist) const {
  return joints_from_flange_twist(q, flange_twist_from_camera(camera_twist));
}

DlsSolution ScrewMapper::joints_from_flange_twist(const JointVector& q,
                                                  const Twist& flange_twist) const {
  return damped_least_squares(arm_.jacobian_flange(q), flange_twist, epsilon_, lambda_max_);
}

DlsSolution ScrewMapper::joints_from_base_twist(const JointVector& q,
                                                const Twist& base_twist) const {
  return damped_least_squares(arm_.jacobian_base(q), base_twist, epsilon_, lambda_max_);
}

Twist ScrewMapper::base_twist_from_spatial(const JointVector& q,
                                           const Twist& spatial_twist) const {
  const Eigen::Vector3d origin = arm_.base_from_flange(q).translation();
  Twist base_twist = spatial_twist;
  base_twist.head<3>() += spatial_twist.tail<3>().cross(origin);
  return base_twist;
}

DlsSolution ScrewMapper::joints_from_spatial_twist(const JointVector& q,
                                                   const Twist& spatial_twist) const {
  return joints_from_base_twist(q, base_twist_from_spatial(q, spatial_twist));
}

double ScrewMapper::condition(const JointVector& q) const {
  return kinematics::condition_number(arm_.jacobian_flange(q));
}

}  // namespace vigor::robot_gateway
