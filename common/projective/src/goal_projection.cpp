#include "vigor/projective/goal_projection.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace vigor::projective {

GoalPoint project_transferred(const Matrix34& camera, const Eigen::Matrix4d& H,
                              const Matrix16& H_covariance, const Eigen::Vector4d& reference_point,
                              const Eigen::Matrix4d& point_covariance) {
  GoalPoint g;
  const Eigen::Vector4d Y = reference_point;
  const Eigen::Vector3d x = camera * (H * Y);
  if (!(std::abs(x(2)) > 1e-12 * x.norm())) return g;
  g.pixel = x.head<2>() / x(2);
  g.valid = g.pixel.allFinite();
  if (!g.valid) return g;
  // d pixel / d x for the division by the third coordinate.
  Eigen::Matrix<double, 2, 3> D;
  D << 1 / x(2), 0, -g.pixel.x() / x(2), 0, 1 / x(2), -g.pixel.y() / x(2);
  // d (H Y) / d H(r, c) = e_r Y_c: column r + 4 c of a 4 x 16 matrix.
  Eigen::Matrix<double, 4, 16> dHY_dH = Eigen::Matrix<double, 4, 16>::Zero();
  for (int c = 0; c < 4; ++c) dHY_dH.block<4, 4>(0, 4 * c) = Y(c) * Eigen::Matrix4d::Identity();
  const Eigen::Matrix<double, 2, 16> J_H = D * camera * dHY_dH;
  const Eigen::Matrix<double, 2, 4> J_Y = D * camera * H;
  g.covariance = J_H * H_covariance * J_H.transpose() + J_Y * point_covariance * J_Y.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(g.covariance);
  g.sigma_px = std::sqrt(std::max(eig.eigenvalues()(1), 0.0));
  return g;
}

}  // namespace vigor::projective
