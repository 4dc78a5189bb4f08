#pragma once
// Homogeneous points and their conditioning. A projective point of P^3 is kept as a unit
// 4-vector and never divided by its last coordinate: after a projective change of basis a point
// can lie on or near the plane at infinity.
#include <Eigen/Core>
#include <vector>

namespace vigor::projective {

using Matrix34 = Eigen::Matrix<double, 3, 4>;

// The image of X through camera P in pixels. X on P's principal plane (no finite image)
// gives a non-finite result, which every caller treats as "not seen".
Eigen::Vector2d project(const Matrix34& P, const Eigen::Vector4d& X);

// Hartley's normalisation (Hartley & Zisserman 2003, §4.4.4): the similarity taking the points'
// centroid to the origin and their mean distance from it to sqrt(2). Identity for fewer than
// two distinct points.
Eigen::Matrix3d hartley_normalisation(const std::vector<Eigen::Vector2d>& points);

// The projective normalisation of 3-D points that needs no division: the 4x4 W that makes the
// second moment of the unit 4-vectors W X_i isotropic, (1/n) sum W X X^T W^T = I / 4. The DLT's
// rows then have comparable weight whatever basis the reconstruction came in.
Eigen::Matrix4d whitening(const std::vector<Eigen::Vector4d>& points);

// An orthonormal basis of the tangent space of the unit sphere at v / |v| (the columns: n-1
// unit vectors orthogonal to v). Steps in it move a homogeneous quantity without changing its
// scale, which carries no information.
Eigen::MatrixXd tangent_basis(const Eigen::VectorXd& v);

// v + B step, renormalised: the retraction onto the unit sphere.
Eigen::VectorXd retract(const Eigen::VectorXd& v, const Eigen::MatrixXd& basis,
                        const Eigen::VectorXd& step);

}  // namespace vigor::projective
