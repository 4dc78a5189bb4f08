#pragma once
// Views of the mock-up shared by the rendered-scene tracking tests.
#include <Eigen/Geometry>
#include <cstdlib>
#include <string>

namespace vigor::edge_tracker::testing {

inline std::string ship_part_path() {
  const char* dir = std::getenv("VIGOR_SOURCE_DIR");
  return std::string(dir ? dir : "/work/main") + "/deploy/models/ship_part.obj";
}

// camera_from_object for a camera at `eye` looking at `target` (object frame, z up).
inline Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d object_from_camera = Eigen::Isometry3d::Identity();
  object_from_camera.linear() << x, y, z;
  object_from_camera.translation() = eye;
  return object_from_camera.inverse();
}

}  // namespace vigor::edge_tracker::testing
