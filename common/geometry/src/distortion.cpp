#include "distortion.hpp"

#include <Eigen/LU>
#include <cmath>

namespace vigor::geometry::detail {

namespace {

// OpenCV's radial-tangential model (cv::projectPoints): plumb_bob is the rational one with
// k4 = k5 = k6 = 0.
//   radial = (1 + k1 r2 + k2 r4 + k3 r6) / (1 + k4 r2 + k5 r4 + k6 r6)
//   xd = x radial + 2 p1 x y + p2 (r2 + 2 x^2),  yd = y radial + p1 (r2 + 2 y^2) + 2 p2 x y
Eigen::Vector2d distort_rational(const double* c, const Eigen::Vector2d& p, Eigen::Matrix2d* J) {
  const double k1 = c[0], k2 = c[1], p1 = c[2], p2 = c[3], k3 = c[4], k4 = c[5], k5 = c[6],
               k6 = c[7];
  const double x = p.x(), y = p.y();
  const double r2 = x * x + y * y;
  const double num = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double den = 1.0 + r2 * (k4 + r2 * (k5 + r2 * k6));
  const double radial = num / den;
  const Eigen::Vector2d xd(x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
                           y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y);
  if (J) {
    const double dnum = k1 + r2 * (2.0 * k2 + r2 * 3.0 * k3);  // d num / d r2
    const double dden = k4 + r2 * (2.0 * k5 + r2 * 3.0 * k6);
    const double g = (dnum * den - num * dden) / (den * den);  // d radial / d r2
    (*J)(0, 0) = radial + 2.0 * g * x * x + 2.0 * p1 * y + 6.0 * p2 * x;
    (*J)(0, 1) = 2.0 * g * x * y + 2.0 * p1 * x + 2.0 * p2 * y;
    (*J)(1, 0) = 2.0 * g * x * y + 2.0 * p1 * x + 2.0 * p2 * y;
    (*J)(1, 1) = radial + 2.0 * g * y * y + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return xd;
}

// cv::fisheye: theta = atan(r), theta_d = theta (1 + k1 th^2 + k2 th^4 + k3 th^6 + k4 th^8),
// xd = (theta_d / r) x.
Eigen::Vector2d distort_equidistant(const double* c, const Eigen::Vector2d& p,
                                    Eigen::Matrix2d* J) {
  const double r = p.norm();
  if (r < 1e-10) {  // scale -> 1 and its derivative -> 0 (error ~ r^2)
    if (J) J->setIdentity();
    return p;
  }
  const double th = std::atan(r);
  const double th2 = th * th;
  const double poly = 1.0 + th2 * (c[0] + th2 * (c[1] + th2 * (c[2] + th2 * c[3])));
  const double th_d = th * poly;
  const double s = th_d / r;
  if (J) {
    const double dth_d_dth =
        1.0 + th2 * (3.0 * c[0] + th2 * (5.0 * c[1] + th2 * (7.0 * c[2] + th2 * 9.0 * c[3])));
    const double dth_dr = 1.0 / (1.0 + r * r);
    const double ds_dr = (dth_d_dth * dth_dr * r - th_d) / (r * r);
    // d(s x)/dx = s I + x (ds/dr) x^T / r
    *J = s * Eigen::Matrix2d::Identity() + (ds_dr / r) * p * p.transpose();
  }
  return s * p;
}

}  // namespace

Eigen::Vector2d distort(DistortionModel model, const double* c, const Eigen::Vector2d& x,
                        Eigen::Matrix2d* J) {
  switch (model) {
    case DistortionModel::kPlumbBob:
    case DistortionModel::kRationalPolynomial:
      return distort_rational(c, x, J);
    case DistortionModel::kEquidistant:
      return distort_equidistant(c, x, J);
    case DistortionModel::kNone:
      break;
  }
  if (J) J->setIdentity();
  return x;
}

bool undistort(DistortionModel model, const double* c, const Eigen::Vector2d& xd,
               Eigen::Vector2d& x) {
  x = xd;
  if (model == DistortionModel::kNone) return true;
  constexpr int kMaxIterations = 50;
  for (int it = 0; it < kMaxIterations; ++it) {
    Eigen::Matrix2d J;
    const Eigen::Vector2d residual = distort(model, c, x, &J) - xd;
    if (residual.norm() < 1e-12) return true;
    const double det = J.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-12) return false;
    Eigen::Vector2d step = J.inverse() * residual;
    // Damp steps that would leave the region where the model is meaningful.
    const double limit = 0.5 * (1.0 + x.norm());
    if (step.norm() > limit) step *= limit / step.norm();
    x -= step;
  }
  return (distort(model, c, x, nullptr) - xd).norm() < 1e-9;
}

}  // namespace vigor::geometry::detail
