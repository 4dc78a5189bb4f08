#pragma once
// Paper §3.2, the image-based servo's two formulas:
//
//   image Jacobian of a point P = (X, Y, Z) in camera coordinates, for the point moving with the
//   screw [V_C Omega_C] (its velocity V_C + Omega_C x P):
//     (u', v') = diag(alpha_u, alpha_v) [ 1/Z  0   -X/Z^2  -XY/Z^2     1+X^2/Z^2  -Y/Z ]
//                                       [ 0   1/Z  -Y/Z^2  -(1+Y^2/Z^2)  XY/Z^2    X/Z ] [V_C; Omega_C]
//
//   the screw moved from the robot frame R to the camera (P_C = R P_R + t):
//     [V_C; Omega_C] = [ R  -R S(-R^T t) ; 0  R ] [V_R; Omega_R]      (-R S(-R^T t) = S(t) R)
//
// so that (u', v') = J(P) [V_R; Omega_R] with J(P) the product. Note the sign: the paper's
// matrix is for a moving point seen by a fixed camera, the opposite of the usual eye-in-hand
// interaction matrix (a moving camera, Chaumette & Hutchinson).
#include <Eigen/Geometry>

namespace vigor::ibvs_servo {

using Matrix26 = Eigen::Matrix<double, 2, 6>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// The image Jacobian of §3.2 (pixels per unit screw) at P in camera coordinates, Z > 0.
Matrix26 point_image_jacobian(const Eigen::Vector3d& p_camera, double alpha_u, double alpha_v);

// The screw transform of §3.2 from the robot (base) frame to the camera's, camera_from_base =
// (R, t).
Matrix6 screw_transform(const Eigen::Isometry3d& camera_from_base);

}  // namespace vigor::ibvs_servo
