#pragma once
// Lens distortion on normalised image coordinates, with its 2x2 Jacobian (private to the library).

#include <Eigen/Core>

#include "vigor/geometry/camera_model.hpp"

namespace vigor::geometry::detail {

// xd = distort(x); J = d xd / d x. `c` holds 8 coefficients (trailing ones zero when unused).
Eigen::Vector2d distort(DistortionModel model, const double* c, const Eigen::Vector2d& x,
                        Eigen::Matrix2d* J);

// The x with distort(x) = xd, by Newton's method from x = xd; returns false if it does not
// converge to 1e-12 within the iteration limit (the best estimate is still written).
bool undistort(DistortionModel model, const double* c, const Eigen::Vector2d& xd,
               Eigen::Vector2d& x);

}  // namespace vigor::geometry::detail
