#pragma once
// Shared helpers for the scene tests: model paths, cameras and random viewpoints.

#include <Eigen/Geometry>
#include <cstdlib>
#include <random>
#include <string>

#include <vigor/geometry/camera_model.hpp>

namespace vigor::scene::test {

inline std::string source_dir() {
  const char* dir = std::getenv("VIGOR_SOURCE_DIR");
  return dir ? dir : VIGOR_SCENE_TEST_SOURCE_DIR;
}
inline std::string ship_part_path() { return source_dir() + "/deploy/models/ship_part.obj"; }
inline std::string comb_path() { return source_dir() + "/tests/scene/data/comb.obj"; }

inline geometry::CameraModel default_camera() { return geometry::CameraModel(geometry::CameraIntrinsics{}); }

// camera_from_object for a camera at `eye` (object frame) looking at `target`, with image rows
// roughly along -up.
inline Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                 const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ()) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up);
  if (x.norm() < 1e-6) x = z.cross(Eigen::Vector3d::UnitY());
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d object_from_camera_rotation;
  object_from_camera_rotation << x, y, z;
  Eigen::Isometry3d object_from_camera = Eigen::Isometry3d::Identity();
  object_from_camera.linear() = object_from_camera_rotation;
  object_from_camera.translation() = eye;
  return object_from_camera.inverse();
}

// A random viewpoint on the upper hemisphere around the origin: distance in [d0, d1], elevation
// above `min_elevation` (radians), looking at a point jittered around the origin, rolled.
inline Eigen::Isometry3d random_view(std::mt19937& rng, double d0, double d1, double min_elevation,
                                     double target_jitter = 0.02) {
  std::uniform_real_distribution<double> u(0, 1);
  const double distance = d0 + (d1 - d0) * u(rng);
  const double azimuth = 2 * M_PI * u(rng);
  const double elevation = min_elevation + (M_PI / 2 - min_elevation) * u(rng);
  const Eigen::Vector3d eye = distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                         std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  const Eigen::Vector3d target = target_jitter * Eigen::Vector3d(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
  Eigen::Isometry3d camera_from_object = look_at(eye, target);
  const Eigen::Isometry3d roll(Eigen::AngleAxisd((2 * u(rng) - 1) * 0.5, Eigen::Vector3d::UnitZ()));
  return roll * camera_from_object;
}

}  // namespace vigor::scene::test
