#pragma once
// SE(3) in the 4x4 matrix representation of the paper (eq. 5), its Lie algebra and the maps
// between them. Twists are 6-vectors xi = (v, w), translation first, as the generators of eq. 6:
//
//   hat(xi) = sum_i xi_i G_i = [ hat(w)  v ]        hat(w) = [  0  -w3   w2 ]
//                              [   0     0 ]                 [  w3   0  -w1 ]
//                                                            [ -w2  w1    0 ]
//
// Convention: G_1..G_3 translate along x, y, z; G_4..G_6 = hat(e_x), hat(e_y), hat(e_z) (the
// standard right-handed rotation generators). The generators G_4-G_6 printed in the paper's eq. 6
// are the NEGATIVES of these (its G_4 has +1 at row 2, column 3); we keep the standard sign so
// that exp(hat((0,0,0, 0,0,t))) rotates x towards y by +t, like every other library.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vigor::geometry {

using Vector6d = Eigen::Matrix<double, 6, 1>;  // twist (v, w): translation first, as eq. 6
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// G_{i+1} of eq. 6 for i = 0..5 (standard sign, see above). Throws std::out_of_range otherwise.
Eigen::Matrix4d generator(int i);

// hat(w) v = w x v.
Eigen::Matrix3d hat(const Eigen::Vector3d& w);
// hat(xi) = sum_i xi_i G_i.
Eigen::Matrix4d hat(const Vector6d& xi);
// Inverse of hat(xi): reads v from the last column and w from the skew block (its lower triangle).
Vector6d vee(const Eigen::Matrix4d& X);

// exp(hat(w)) = I + sin(t)/t hat(w) + (1 - cos(t))/t^2 hat(w)^2, t = |w| (Rodrigues).
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w);
// The rotation vector w with |w| <= pi and so3_exp(w) = R. Angle from atan2(sin, cos), so it is
// accurate over the whole range; the axis comes from the skew part for small angles and from the
// symmetric part near pi (where the skew part vanishes). R must be a rotation.
Eigen::Vector3d so3_log(const Eigen::Matrix3d& R);

// Eq. 12's exponential map: exp(hat(xi)) = [ so3_exp(w)  V(w) v ], with
//   V(w) = I + (1 - cos t)/t^2 hat(w) + (t - sin t)/t^3 hat(w)^2.
Eigen::Isometry3d se3_exp(const Vector6d& xi);
// Inverse of se3_exp for rotation angles <= pi: w = so3_log(R), v = V(w)^-1 t.
Vector6d se3_log(const Eigen::Isometry3d& T);

// Ad_T with T exp(hat(xi)) T^-1 = exp(hat(Ad_T xi)):  Ad_T = [ R  hat(t) R ]
//                                                            [ 0     R     ]
Matrix6d adjoint(const Eigen::Isometry3d& T);

// The pose [so3_exp(rotvec) t].
Eigen::Isometry3d from_translation_rotvec(const Eigen::Vector3d& t, const Eigen::Vector3d& rotvec);

// True when every entry is finite, the bottom row is (0 0 0 1) and the linear part is a rotation
// (R R^T = I within 1e-6 and det R = +1 within 1e-6).
bool is_finite(const Eigen::Isometry3d& T);

}  // namespace vigor::geometry
