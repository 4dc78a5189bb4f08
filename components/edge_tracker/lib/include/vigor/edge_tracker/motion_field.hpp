#pragma once
// Image motion of a model point under the six generators of SE(3) (paper eqs. 7-8) and under the
// intrinsic parameters (§2.6), and its component along the projected edge's normal (§2.2.1,
// L_i . n). The one implementation of these: the node sampler takes its normals from here, the
// solver's edge term its normals and rows.
//
// The pose is updated by right multiplication (eq. 12), E <- E exp(sum_i alpha_i G_i), so the
// generators act in the OBJECT frame: d/d alpha_i of E exp(alpha_i G_i) X at 0 is E G_i X (eq. 7),
// i.e. R (G_i X)_xyz in camera coordinates. Its image motion is the projection Jacobian times it.
// Eq. 8 as printed reads u'/w + u w'/w^2; the derivative of u/w is u'/w - u w'/w^2. The camera
// model's analytic Jacobian computes exactly that (and the lens distortion on top).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include <vigor/geometry/camera_model.hpp>

namespace vigor::edge_tracker {

using Matrix23d = Eigen::Matrix<double, 2, 3>;
using Matrix26d = Eigen::Matrix<double, 2, 6>;
using Matrix24d = Eigen::Matrix<double, 2, 4>;
using RowVector6d = Eigen::Matrix<double, 1, 6>;

// An edge is seen end-on, and has no image normal, when its image tangent |J d| is at most this
// times |d| (d its direction in camera coordinates). J is about f/z (~1e3 px/m at the cell's
// distances), so this is an edge within ~1e-12 rad of the line of sight: it only catches an
// exactly end-on edge, whose tangent is rounding noise.
inline constexpr double kEndOnTolerance = 1e-9;

// The unit normal of the projected edge through a point whose projection has Jacobian J
// (d pixel / d camera coordinates), the edge running along `direction_camera` (any length): the
// image tangent J d turned by +90 deg, n = (-t_y, t_x) / |t|. False if the edge is seen end-on.
inline bool projected_edge_normal(const Matrix23d& J, const Eigen::Vector3d& direction_camera,
                                  Eigen::Vector2d& normal) {
  const Eigen::Vector2d tangent = J * direction_camera;
  const double square = tangent.squaredNorm();
  if (!(square > kEndOnTolerance * kEndOnTolerance * direction_camera.squaredNorm())) return false;
  normal = Eigen::Vector2d(-tangent.y(), tangent.x()) / std::sqrt(square);
  return true;
}

// The row (L_1 . n, ..., L_6 . n) of eqs. 7-8: how far the image of `point_object` moves along
// the image direction n per unit alpha_i. J is its projection Jacobian, R the rotation of
// camera_from_object. By eq. 7, (G_i X)_xyz is e_i for the translations and e_i x X for the
// rotations, R times that in the camera frame; eq. 8 (sign corrected) is J. So the row is
// n^T J R [I  -hat(X)] = [g, -g hat(X)] = [g, X x g] with g = n^T J R.
inline RowVector6d pose_row(const Matrix23d& J, const Eigen::Matrix3d& R,
                            const Eigen::Vector3d& point_object, const Eigen::Vector2d& normal) {
  const Eigen::RowVector3d g = normal.transpose() * J * R;
  RowVector6d row;
  row.head<3>() = g;
  row.tail<3>() = point_object.cross(g.transpose()).transpose();
  return row;
}

// The row n . d(pixel)/d(fx, fy, cx, cy) at `pixel` (skew and distortion held fixed):
// u = fx xd + skew yd + cx, v = fy yd + cy at the distorted normalised (xd, yd) behind the pixel.
inline Eigen::RowVector4d intrinsics_row(const geometry::CameraIntrinsics& k,
                                         const Eigen::Vector2d& pixel,
                                         const Eigen::Vector2d& normal) {
  const double yd = (pixel.y() - k.cy) / k.fy;
  const double xd = (pixel.x() - k.cx - k.skew * yd) / k.fx;
  return {normal.x() * xd, normal.y() * yd, normal.x(), normal.y()};
}

// Columns L_1..L_6: d(pixel)/d(alpha_i) for the generators G_1..G_6 (translation first); its rows
// are pose_row() along the image axes. False if the point is behind the camera.
bool pose_motion_fields(const geometry::CameraModel& camera,
                        const Eigen::Isometry3d& camera_from_object,
                        const Eigen::Vector3d& point_object, Eigen::Vector2d& pixel,
                        Matrix26d& L);

// A node seen at a pose: its pixel, the unit normal of its projected edge (d the edge direction
// in the object frame) and its row of eqs. 7-8 along that normal.
struct NodeProjection {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  RowVector6d row = RowVector6d::Zero();
};
// False if the point is behind the camera or its edge is seen end-on.
bool project_node(const geometry::CameraModel& camera, const Eigen::Isometry3d& camera_from_object,
                  const Eigen::Vector3d& point_object, const Eigen::Vector3d& direction_object,
                  NodeProjection& out);

// Columns d(pixel)/d(fx, fy, cx, cy) at a point in camera coordinates (skew and distortion
// coefficients held fixed); its rows are intrinsics_row() along the image axes. Focal length and
// aspect ratio of §2.6 span the same two directions as fx and fy. False if the point is behind
// the camera.
bool intrinsics_motion_fields(const geometry::CameraModel& camera,
                              const Eigen::Vector3d& point_camera, Matrix24d& L);

// The intrinsics moved by delta = (dfx, dfy, dcx, dcy).
geometry::CameraIntrinsics with_intrinsics_step(const geometry::CameraIntrinsics& k,
                                                const Eigen::Vector4d& delta);

}  // namespace vigor::edge_tracker
