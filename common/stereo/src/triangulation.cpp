#include "vigor/stereo/triangulation.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace vigor::stereo {

std::optional<Triangulated> triangulate(const std::vector<CameraView>& views,
                                        const std::vector<Eigen::Vector2d>& pixels) {
  const std::size_t n = views.size();
  if (n < 2 || pixels.size() != n) return std::nullopt;
  // Linear: x_i ~ [R_i | t_i] X on the normalised (undistorted) ray of each view.
  Eigen::MatrixXd A(2 * n, 4);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d ray = views[i].camera->unproject(pixels[i]);
    Eigen::Matrix<double, 3, 4> P;
    P.leftCols<3>() = views[i].camera_from_base.rotation();
    P.col(3) = views[i].camera_from_base.translation();
    A.row(static_cast<Eigen::Index>(2 * i)) = ray.x() * P.row(2) - P.row(0);
    A.row(static_cast<Eigen::Index>(2 * i + 1)) = ray.y() * P.row(2) - P.row(1);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d h = svd.matrixV().col(3);
  if (std::abs(h(3)) < 1e-12) return std::nullopt;
  Eigen::Vector3d X = h.head<3>() / h(3);
  // Gauss-Newton on the pixel residuals (distortion included), a few steps from the DLT point.
  for (int iteration = 0; iteration < 10; ++iteration) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d pc = views[i].camera_from_base * X;
      Eigen::Vector2d pixel;
      Eigen::Matrix<double, 2, 3> J;
      if (!views[i].camera->project_with_jacobian(pc, pixel, J)) return std::nullopt;
      const Eigen::Matrix<double, 2, 3> Jx = J * views[i].camera_from_base.rotation();
      const Eigen::Vector2d r = pixel - pixels[i];
      JtJ += Jx.transpose() * Jx;
      Jtr += Jx.transpose() * r;
    }
    // Nearly parallel rays: the depth is not determined.
    const Eigen::Vector3d eigen = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(JtJ).eigenvalues();
    if (!(eigen(0) > 1e-12 * eigen(2))) return std::nullopt;
    const Eigen::Vector3d step = JtJ.ldlt().solve(-Jtr);
    if (!step.allFinite()) return std::nullopt;
    X += step;
    if (step.norm() < 1e-10) break;
  }
  // The residual at the final point.
  double sum2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector2d pixel;
    if (!views[i].camera->project(views[i].camera_from_base * X, pixel)) return std::nullopt;
    sum2 += (pixel - pixels[i]).squaredNorm();
  }
  return Triangulated{X, std::sqrt(sum2 / static_cast<double>(n))};
}

}  // namespace vigor::stereo
