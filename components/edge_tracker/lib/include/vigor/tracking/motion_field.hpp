#pragma once
// Image motion of a model point under the six generators of SE(3) (paper eqs. 7-8) and under the
// intrinsic parameters (§2.6), and its component along the edge normal (§2.2.1, L_i . n).
//
// The pose is updated by right multiplication (eq. 12), E <- E exp(sum_i alpha_i G_i), so the
// generators act in the OBJECT frame: d/d alpha_i of E exp(alpha_i G_i) X at 0 is E G_i X (eq. 7),
// i.e. R (G_i X)_xyz in camera coordinates. Its image motion is the projection Jacobian times it.
// Eq. 8 as printed reads u'/w + u w'/w^2; the derivative of u/w is u'/w - u w'/w^2. The camera
// model's analytic Jacobian computes exactly that (and the lens distortion on top).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vigor/geometry/camera_model.hpp>

namespace vigor::tracking {

using Matrix26d = Eigen::Matrix<double, 2, 6>;
using Matrix24d = Eigen::Matrix<double, 2, 4>;
using RowVector6d = Eigen::Matrix<double, 1, 6>;

// Columns L_1..L_6: d(pixel)/d(alpha_i) for the generators G_1..G_6 (translation first).
// False if the point is behind the camera.
bool pose_motion_fields(const geometry::CameraModel& camera,
                        const Eigen::Isometry3d& camera_from_object,
                        const Eigen::Vector3d& point_object, Eigen::Vector2d& pixel,
                        Matrix26d& L);

// A node seen at a pose: its pixel, the unit normal of its projected edge (tangent J R d turned by
// +90 deg, d the edge direction in the object frame) and the pose motion fields.
struct NodeProjection {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  Matrix26d L = Matrix26d::Zero();
};
// False if the point is behind the camera or its edge is seen end-on.
bool project_node(const geometry::CameraModel& camera, const Eigen::Isometry3d& camera_from_object,
                  const Eigen::Vector3d& point_object, const Eigen::Vector3d& direction_object,
                  NodeProjection& out);

// Columns d(pixel)/d(fx, fy, cx, cy) at a point in camera coordinates (skew and distortion
// coefficients held fixed). Focal length and aspect ratio of §2.6 span the same two directions
// as fx and fy. False if the point is behind the camera.
bool intrinsics_motion_fields(const geometry::CameraModel& camera,
                              const Eigen::Vector3d& point_camera, Matrix24d& L);

// The intrinsics moved by delta = (dfx, dfy, dcx, dcy).
geometry::CameraIntrinsics with_intrinsics_step(const geometry::CameraIntrinsics& k,
                                                const Eigen::Vector4d& delta);

}  // namespace vigor::tracking
