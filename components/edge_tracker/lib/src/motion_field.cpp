#include "vigor/tracking/motion_field.hpp"

#include <vigor/geometry/se3.hpp>

namespace vigor::tracking {

namespace {

// eq. 7: E G_i X. (G_i X)_xyz = e_i for the translations and e_i x X for the rotations, so
// [G_1 X .. G_6 X]_xyz = [ I  -hat(X) ]; eq. 8 (sign corrected) is the projection Jacobian J.
Matrix26d fields_from_jacobian(const Eigen::Matrix<double, 2, 3>& J,
                               const Eigen::Isometry3d& camera_from_object,
                               const Eigen::Vector3d& point_object) {
  Eigen::Matrix<double, 3, 6> dX;
  dX.leftCols<3>().setIdentity();
  dX.rightCols<3>() = -geometry::hat(point_object);
  return J * camera_from_object.linear() * dX;
}

}  // namespace

bool pose_motion_fields(const geometry::CameraModel& camera,
                        const Eigen::Isometry3d& camera_from_object,
                        const Eigen::Vector3d& point_object, Eigen::Vector2d& pixel,
                        Matrix26d& L) {
  Eigen::Matrix<double, 2, 3> J;
  if (!camera.project_with_jacobian(camera_from_object * point_object, pixel, J)) return false;
  L = fields_from_jacobian(J, camera_from_object, point_object);
  return true;
}

bool project_node(const geometry::CameraModel& camera, const Eigen::Isometry3d& camera_from_object,
                  const Eigen::Vector3d& point_object, const Eigen::Vector3d& direction_object,
                  NodeProjection& out) {
  Eigen::Matrix<double, 2, 3> J;
  if (!camera.project_with_jacobian(camera_from_object * point_object, out.pixel, J)) {
    return false;
  }
  const Eigen::Vector2d tangent = J * (camera_from_object.linear() * direction_object);
  const double norm = tangent.norm();
  if (!(norm > 1e-12)) return false;
  out.normal = Eigen::Vector2d(-tangent.y(), tangent.x()) / norm;
  out.L = fields_from_jacobian(J, camera_from_object, point_object);
  return true;
}

bool intrinsics_motion_fields(const geometry::CameraModel& camera,
                              const Eigen::Vector3d& point_camera, Matrix24d& L) {
  Eigen::Vector2d pixel;
  if (!camera.project(point_camera, pixel)) return false;
  // u = fx xd + skew yd + cx, v = fy yd + cy: recover the distorted normalised (xd, yd).
  const auto& k = camera.intrinsics();
  const double yd = (pixel.y() - k.cy) / k.fy;
  const double xd = (pixel.x() - k.cx - k.skew * yd) / k.fx;
  L << xd, 0.0, 1.0, 0.0,  //
      0.0, yd, 0.0, 1.0;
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

}  // namespace vigor::tracking
