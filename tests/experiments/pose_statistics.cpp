#include "pose_statistics.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>

#include "vigor/geometry/se3.hpp"

namespace vigor::experiments {

PoseOffset pose_offset(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return {(a.translation() - b.translation()).norm(),
          geometry::so3_log(a.linear() * b.linear().transpose()).norm()};
}

CircleFit fit_circle_3d(const std::vector<Eigen::Vector3d>& points) {
  const auto n = static_cast<Eigen::Index>(points.size());
  if (n < 3) throw std::invalid_argument("fit_circle_3d: needs at least 3 points");
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p / static_cast<double>(n);
  Eigen::MatrixXd D(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    D.row(i) = (points[static_cast<size_t>(i)] - centroid).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(D, Eigen::ComputeThinV);
  const Eigen::Vector3d u = svd.matrixV().col(0), v = svd.matrixV().col(1);
  const Eigen::Vector3d normal = svd.matrixV().col(2);
  if (svd.singularValues()(1) <= 1e-12 * std::max(1.0, svd.singularValues()(0))) {
    throw std::invalid_argument("fit_circle_3d: the points lie on a line");
  }

  // In-plane coordinates; Kasa: x^2 + y^2 = 2 a x + 2 b y + k, R^2 = k + a^2 + b^2.
  Eigen::VectorXd x(n), y(n);
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd rhs(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d d = points[static_cast<size_t>(i)] - centroid;
    x(i) = d.dot(u);
    y(i) = d.dot(v);
    A.row(i) << 2 * x(i), 2 * y(i), 1;
    rhs(i) = x(i) * x(i) + y(i) * y(i);
  }
  const Eigen::Vector3d kasa = A.colPivHouseholderQr().solve(rhs);
  double a = kasa(0), b = kasa(1), r = std::sqrt(kasa(2) + a * a + b * b);

  // Gauss-Newton on e_i = |(x_i, y_i) - (a, b)| - r.
  for (int iteration = 0; iteration < 50; ++iteration) {
    Eigen::MatrixXd J(n, 3);
    Eigen::VectorXd e(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double dx = x(i) - a, dy = y(i) - b, rho = std::hypot(dx, dy);
      e(i) = rho - r;
      J.row(i) << -dx / rho, -dy / rho, -1;
    }
    const Eigen::Vector3d delta = (J.transpose() * J).ldlt().solve(-J.transpose() * e);
    a += delta(0);
    b += delta(1);
    r += delta(2);
    if (delta.norm() < 1e-15 * std::max(1.0, r)) break;
  }

  CircleFit fit;
  fit.centre = centroid + a * u + b * v;
  fit.normal = normal;
  fit.radius = r;
  double ss = 0, ss_plane = 0;
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - fit.centre;
    const double h = d.dot(normal);
    const double rho = (d - h * normal).norm();
    const double distance = std::hypot(h, rho - r);
    ss += distance * distance;
    ss_plane += h * h;
    fit.max_residual = std::max(fit.max_residual, distance);
  }
  fit.rms_residual = std::sqrt(ss / static_cast<double>(n));
  fit.rms_out_of_plane = std::sqrt(ss_plane / static_cast<double>(n));
  return fit;
}

}  // namespace vigor::experiments
