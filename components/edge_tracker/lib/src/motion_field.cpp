#include "vigor/edge_tracker/motion_field.hpp"

namespace vigor::edge_tracker {

bool pose_motion_fields(const geometry::CameraModel& camera,
                        const Eigen::Isometry3d& camera_from_object,
                        const Eigen::Vector3d& point_object, Eigen::Vector2d& pixel,
                        Matrix26d& L) {
  Matrix23d J;
  if (!camera.project_with_jacobian(camera_from_object * point_object, pixel, J)) return false;
  const Eigen::Matrix3d& R = camera_from_object.linear();
  L.row(0) = pose_row(J, R, point_object, Eigen::Vector2d::UnitX());
  L.row(1) = pose_row(J, R, point_object, Eigen::Vector2d::UnitY());
  return true;
}

bool project_node(const geometry::CameraModel& camera, const Eigen::Isometry3d& camera_from_object,
                  const Eigen::Vector3d& point_object, const Eigen::Vector3d& direction_object,
                  NodeProjection& out) {
  const Eigen::Matrix3d& R = camera_from_object.linear();
  Matrix23d J;
  if (!camera.project_with_jacobian(camera_from_object * point_object, out.pixel, J)) {
    return false;
  }
  if (!projected_edge_normal(J, R * direction_object, out.normal)) return false;
  out.row = pose_row(J, R, point_object, out.normal);
  return true;
}

bool intrinsics_motion_fields(const geometry::CameraModel& camera,
                              const Eigen::Vector3d& point_camera, Matrix24d& L) {
  Eigen::Vector2d pixel;
  if (!camera.project(point_camera, pixel)) return false;
  L.row(0) = intrinsics_row(camera.intrinsics(), pixel, Eigen::Vector2d::UnitX());
  L.row(1) = intrinsics_row(camera.intrinsics(), pixel, Eigen::Vector2d::UnitY());
  return true;
}

geometry::CameraIntrinsics with_intrinsics_step(const geometry::CameraIntrinsics& k,
                                                const Eigen::Vector4d& delta) {
  geometry::CameraIntrinsics out = k;
  out.fx += delta(0);
  out.fy += delta(1);
  out.cx += delta(2);
  out.cy += delta(3);
  return out;
}

}  // namespace vigor::edge_tracker
