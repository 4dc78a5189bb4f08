#include "vigor/projective/homogeneous.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>

namespace vigor::projective {

Eigen::Vector2d project(const Matrix34& P, const Eigen::Vector4d& X) {
  const Eigen::Vector3d x = P * X;
  return x.head<2>() / x(2);
}

Eigen::Matrix3d hartley_normalisation(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Matrix3d N = Eigen::Matrix3d::Identity();
  if (points.size() < 2) return N;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  double mean_distance = 0;
  for (const auto& p : points) mean_distance += (p - centroid).norm();
  mean_distance /= static_cast<double>(points.size());
  if (!(mean_distance > 0)) return N;
  const double s = std::sqrt(2.0) / mean_distance;
  N << s, 0, -s * centroid.x(), 0, s, -s * centroid.y(), 0, 0, 1;
  return N;
}

Eigen::Matrix4d whitening(const std::vector<Eigen::Vector4d>& points) {
  Eigen::Matrix4d moment = Eigen::Matrix4d::Zero();
  for (const auto& X : points) {
    const Eigen::Vector4d u = X.normalized();
    moment += u * u.transpose();
  }
  moment /= static_cast<double>(points.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(moment);
  // Directions without spread (fewer than 4 independent points) are left as they are; the
  // callers refuse such configurations with a reason before they get here.
  Eigen::Vector4d scale;
  for (int i = 0; i < 4; ++i) {
    const double lambda = eig.eigenvalues()(i);
    scale(i) = lambda > 1e-12 ? 0.5 / std::sqrt(lambda) : 1.0;
  }
  return scale.asDiagonal() * eig.eigenvectors().transpose();
}

Eigen::MatrixXd tangent_basis(const Eigen::VectorXd& v) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(v.normalized());
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(v.size(), v.size());
  return Q.rightCols(v.size() - 1);
}

Eigen::VectorXd retract(const Eigen::VectorXd& v, const Eigen::MatrixXd& basis,
                        const Eigen::VectorXd& step) {
  return (v.normalized() + basis * step).normalized();
}

}  // namespace vigor::projective
