#include "vigor/geometry/camera_model.hpp"

#include <cmath>
#include <stdexcept>

#include "distortion.hpp"

namespace vigor::geometry {

std::string to_string(DistortionModel model) {
  switch (model) {
    case DistortionModel::kPlumbBob:
      return "plumb_bob";
    case DistortionModel::kRationalPolynomial:
      return "rational_polynomial";
    case DistortionModel::kEquidistant:
      return "equidistant";
    case DistortionModel::kNone:
      break;
  }
  return "none";
}

int coefficient_count(DistortionModel model) {
  switch (model) {
    case DistortionModel::kPlumbBob:
      return 5;
    case DistortionModel::kRationalPolynomial:
      return 8;
    case DistortionModel::kEquidistant:
      return 4;
    case DistortionModel::kNone:
      break;
  }
  return 0;
}

Eigen::Matrix3d CameraIntrinsics::K() const {
  Eigen::Matrix3d K;
  K << fx, skew, cx,  //
      0.0, fy, cy,    //
      0.0, 0.0, 1.0;
  return K;
}

CameraModel::CameraModel(CameraIntrinsics intrinsics) : intrinsics_(std::move(intrinsics)) {
  const auto& k = intrinsics_;
  if (k.width <= 0 || k.height <= 0) {
    throw std::invalid_argument("CameraModel: image size must be positive, got " +
                                std::to_string(k.width) + "x" + std::to_string(k.height));
  }
  if (!(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0.0 && k.fy > 0.0)) {
    throw std::invalid_argument("CameraModel: fx and fy must be finite and positive, got " +
                                std::to_string(k.fx) + ", " + std::to_string(k.fy));
  }
  if (!(std::isfinite(k.skew) && std::isfinite(k.cx) && std::isfinite(k.cy))) {
    throw std::invalid_argument("CameraModel: skew, cx, cy must be finite");
  }
  const int n = coefficient_count(k.distortion_model);
  if (static_cast<int>(k.distortion.size()) > n) {
    throw std::invalid_argument("CameraModel: distortion model " + to_string(k.distortion_model) +
                                " takes at most " + std::to_string(n) + " coefficients, got " +
                                std::to_string(k.distortion.size()));
  }
  for (size_t i = 0; i < k.distortion.size(); ++i) {
    if (!std::isfinite(k.distortion[i])) {
      throw std::invalid_argument("CameraModel: distortion coefficient " + std::to_string(i) +
                                  " is not finite");
    }
    coefficients_[i] = k.distortion[i];
  }
}

bool CameraModel::project(const Eigen::Vector3d& p_camera, Eigen::Vector2d& pixel) const {
  if (!(p_camera.z() > 0.0)) return false;
  const Eigen::Vector2d x = p_camera.head<2>() / p_camera.z();
  const Eigen::Vector2d xd =
      detail::distort(intrinsics_.distortion_model, coefficients_, x, nullptr);
  const auto& k = intrinsics_;
  pixel = Eigen::Vector2d(k.fx * xd.x() + k.skew * xd.y() + k.cx, k.fy * xd.y() + k.cy);
  return pixel.allFinite();
}

bool CameraModel::project_with_jacobian(const Eigen::Vector3d& p_camera, Eigen::Vector2d& pixel,
                                        Eigen::Matrix<double, 2, 3>& J) const {
  if (!(p_camera.z() > 0.0)) return false;
  const double inv_z = 1.0 / p_camera.z();
  const Eigen::Vector2d x = p_camera.head<2>() * inv_z;
  Eigen::Matrix2d D;
  const Eigen::Vector2d xd = detail::distort(intrinsics_.distortion_model, coefficients_, x, &D);
  const auto& k = intrinsics_;
  pixel = Eigen::Vector2d(k.fx * xd.x() + k.skew * xd.y() + k.cx, k.fy * xd.y() + k.cy);
  // d x / d p = (1/z) [ I  -x ]   (the derivative of X/Z is X'/Z - X Z'/Z^2)
  Eigen::Matrix<double, 2, 3> dx_dp;
  dx_dp << inv_z, 0.0, -x.x() * inv_z,  //
      0.0, inv_z, -x.y() * inv_z;
  Eigen::Matrix2d A;
  A << k.fx, k.skew,  //
      0.0, k.fy;
  J = A * D * dx_dp;
  return pixel.allFinite() && J.allFinite();
}

Eigen::Vector3d CameraModel::unproject(const Eigen::Vector2d& pixel) const {
  const auto& k = intrinsics_;
  const double yd = (pixel.y() - k.cy) / k.fy;
  const double xd = (pixel.x() - k.cx - k.skew * yd) / k.fx;
  Eigen::Vector2d x;
  detail::undistort(k.distortion_model, coefficients_, Eigen::Vector2d(xd, yd), x);
  return Eigen::Vector3d(x.x(), x.y(), 1.0);
}

bool CameraModel::in_image(const Eigen::Vector2d& pixel, double margin) const {
  return pixel.x() >= margin && pixel.y() >= margin &&
         pixel.x() <= intrinsics_.width - 1 - margin &&
         pixel.y() <= intrinsics_.height - 1 - margin;
}

}  // namespace vigor::geometry
