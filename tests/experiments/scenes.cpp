#include "scenes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <vigor/geometry/se3.hpp>

namespace vigor::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// The path as a function of a phase u (dimensionless time); `spec` fixes the distance range.
Eigen::Isometry3d path_at(double u, const TrajectorySpec& spec) {
  const double mid = 0.5 * (spec.min_distance + spec.max_distance);
  const double half = 0.5 * (spec.max_distance - spec.min_distance);
  // Starts at the far end of the distance range (cos), so the tracker begins on the whole part.
  const double distance = mid + half * std::cos(u);
  const double azimuth = (-55 + 35 * std::sin(0.63 * u) + 8 * std::sin(1.7 * u + 0.4)) * kDeg;
  const double elevation = (55 + 12 * std::sin(0.81 * u + 1.1)) * kDeg;
  const Eigen::Vector3d target(0.02 * std::sin(0.9 * u), 0.015 * std::sin(1.3 * u + 0.5), 0.01);
  const double roll = 10 * kDeg * std::sin(0.57 * u + 0.3);
  const Eigen::Vector3d direction(std::cos(elevation) * std::cos(azimuth),
                                  std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  return look_at(target + distance * direction, target, roll);
}

}  // namespace

std::string source_path(const std::string& relative) {
  const char* dir = std::getenv("VIGOR_SOURCE_DIR");
  return std::string(dir ? dir : VIGOR_DEFAULT_SOURCE_DIR) + "/" + relative;
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                          double roll_rad) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d object_from_camera = Eigen::Isometry3d::Identity();
  object_from_camera.linear() << x, y, z;
  object_from_camera.linear() =
      object_from_camera.linear() * Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ());
  object_from_camera.translation() = eye;
  return object_from_camera.inverse();
}

Eigen::Isometry3d offset_pose(const Eigen::Isometry3d& truth, double mm, double deg) {
  geometry::Vector6d xi;
  xi << 0.5, -0.7, 0.5, 0.6, -0.3, 0.74;
  xi.head<3>() = xi.head<3>().normalized() * mm * 1e-3;
  xi.tail<3>() = xi.tail<3>().normalized() * deg * kDeg;
  return truth * geometry::se3_exp(xi);
}

PoseError pose_error(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  return {1e3 * (estimate.translation() - truth.translation()).norm(),
          geometry::so3_log(estimate.linear() * truth.linear().transpose()).norm() / kDeg};
}

Trajectory make_trajectory(const TrajectorySpec& spec) {
  // Peak speeds of the path per unit phase, sampled finely over a long stretch of it.
  constexpr double kStep = 1e-3;
  double peak_speed_per_u = 0, peak_rate_per_u = 0;
  const double seconds = spec.frames / spec.rate_hz;
  // A first guess of the phase span covers at least the sequence (the path is not periodic).
  const double span = std::max(60.0, seconds);
  Eigen::Isometry3d previous = path_at(0, spec);
  for (double u = kStep; u < span; u += kStep) {
    const Eigen::Isometry3d pose = path_at(u, spec);
    const Eigen::Vector3d eye_a = previous.inverse().translation(),
                          eye_b = pose.inverse().translation();
    peak_speed_per_u = std::max(peak_speed_per_u, (eye_b - eye_a).norm() / kStep);
    peak_rate_per_u =
        std::max(peak_rate_per_u,
                 geometry::so3_log(pose.linear() * previous.linear().transpose()).norm() / kStep);
    previous = pose;
  }
  // Phase per second so that neither limit is exceeded anywhere on the path.
  const double u_per_second =
      std::min(spec.max_speed / peak_speed_per_u, spec.max_rate_deg * kDeg / peak_rate_per_u);

  Trajectory trajectory;
  trajectory.min_distance = 1e9;
  const double dt = 1 / spec.rate_hz;
  for (int i = 0; i < spec.frames; ++i) {
    const Eigen::Isometry3d pose = path_at(u_per_second * i * dt, spec);
    const double distance = (pose.inverse().translation() - Eigen::Vector3d(0, 0, 0.01)).norm();
    trajectory.min_distance = std::min(trajectory.min_distance, distance);
    trajectory.max_distance = std::max(trajectory.max_distance, distance);
    if (i > 0) {
      const Eigen::Isometry3d& before = trajectory.camera_from_object.back();
      trajectory.peak_speed =
          std::max(trajectory.peak_speed,
                   (pose.inverse().translation() - before.inverse().translation()).norm() / dt);
      trajectory.peak_rate_deg = std::max(
          trajectory.peak_rate_deg,
          geometry::so3_log(pose.linear() * before.linear().transpose()).norm() / kDeg / dt);
    }
    trajectory.camera_from_object.push_back(pose);
  }
  return trajectory;
}

}  // namespace vigor::experiments
