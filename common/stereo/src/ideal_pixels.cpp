#include "vigor/stereo/ideal_pixels.hpp"

namespace vigor::stereo {

Eigen::Vector2d ideal_pixel(const geometry::CameraModel& model, const Eigen::Vector2d& detected) {
  const auto& k = model.intrinsics();
  const Eigen::Vector3d ray = model.unproject(detected);
  return Eigen::Vector2d(k.fx * ray.x() + k.skew * ray.y() + k.cx, k.fy * ray.y() + k.cy);
}

bool detected_pixel(const geometry::CameraModel& model, const Eigen::Vector2d& ideal,
                    Eigen::Vector2d& detected) {
  const auto& k = model.intrinsics();
  const double y = (ideal.y() - k.cy) / k.fy;
  const double x = (ideal.x() - k.cx - k.skew * y) / k.fx;
  return model.project(Eigen::Vector3d(x, y, 1.0), detected);
}

}  // namespace vigor::stereo
