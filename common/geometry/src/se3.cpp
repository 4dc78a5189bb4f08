#include "vigor/geometry/se3.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vigor::geometry {

namespace {

// Below this angle the closed-form coefficients lose digits; their Taylor series are exact to
// double precision there (next term ~ t^4 < 1e-16).
constexpr double kSmallAngle = 1e-4;

// Coefficients of hat(w) and hat(w)^2 in so3_exp, and of V(w) in se3_exp.
struct ExpCoefficients {
  double sin_t_over_t;          // sin t / t
  double one_minus_cos_over_t2; // (1 - cos t) / t^2
  double t_minus_sin_over_t3;   // (t - sin t) / t^3
};

ExpCoefficients exp_coefficients(double t) {
  const double t2 = t * t;
  if (t < kSmallAngle) {
    return {1.0 - t2 / 6.0, 0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0};
  }
  // 1 - cos t written as 2 sin^2(t/2): the difference loses ~eps/t^2 of relative precision.
  const double half_sin = std::sin(0.5 * t);
  return {std::sin(t) / t, 2.0 * half_sin * half_sin / t2, (t - std::sin(t)) / (t2 * t)};
}

}  // namespace

Eigen::Matrix4d generator(int i) {
  if (i < 0 || i > 5) {
    throw std::out_of_range("vigor::geometry::generator: index " + std::to_string(i) +
                            " outside 0..5");
  }
  Vector6d e = Vector6d::Zero();
  e(i) = 1.0;
  return hat(e);
}

Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0.0, -w.z(), w.y(),  //
      w.z(), 0.0, -w.x(),   //
      -w.y(), w.x(), 0.0;
  return W;
}

Eigen::Matrix4d hat(const Vector6d& xi) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Zero();
  X.topLeftCorner<3, 3>() = hat(Eigen::Vector3d(xi.tail<3>()));
  X.topRightCorner<3, 1>() = xi.head<3>();
  return X;
}

Vector6d vee(const Eigen::Matrix4d& X) {
  Vector6d xi;
  xi << X(0, 3), X(1, 3), X(2, 3), X(2, 1), X(0, 2), X(1, 0);
  return xi;
}

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) {
  const ExpCoefficients c = exp_coefficients(w.norm());
  const Eigen::Matrix3d W = hat(w);
  return Eigen::Matrix3d::Identity() + c.sin_t_over_t * W + c.one_minus_cos_over_t2 * W * W;
}

Eigen::Vector3d so3_log(const Eigen::Matrix3d& R) {
  // R = I + sin t hat(a) + (1 - cos t)(a a^T - I): the skew part gives sin t * a, the trace cos t.
  const Eigen::Vector3d sin_axis(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const Eigen::Vector3d s = 0.5 * sin_axis;
  const double cos_t = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const double sin_t = s.norm();
  const double t = std::atan2(sin_t, cos_t);

  if (cos_t > 0.0) {
    // t < pi/2: s / sin t is well conditioned; t / sin t by its series near 0.
    const double t_over_sin = (t < kSmallAngle) ? 1.0 + t * t / 6.0 : t / sin_t;
    return t_over_sin * s;
  }
  // t >= pi/2: the skew part shrinks towards pi, so take the axis from the symmetric part,
  // (R + R^T)/2 - cos t I = (1 - cos t) a a^T, using its largest diagonal entry's column.
  const Eigen::Matrix3d S = 0.5 * (R + R.transpose()) - cos_t * Eigen::Matrix3d::Identity();
  int k = 0;
  S.diagonal().maxCoeff(&k);
  Eigen::Vector3d axis = S.col(k) / std::sqrt(std::max(S(k, k), 1e-300) * (1.0 - cos_t));
  axis.normalize();
  if (axis.dot(s) < 0.0) axis = -axis;  // the skew part fixes the sign (irrelevant at exactly pi)
  return t * axis;
}

Eigen::Isometry3d se3_exp(const Vector6d& xi) {
  const Eigen::Vector3d v = xi.head<3>();
  const Eigen::Vector3d w = xi.tail<3>();
  const ExpCoefficients c = exp_coefficients(w.norm());
  const Eigen::Matrix3d W = hat(w);
  const Eigen::Matrix3d W2 = W * W;
  const Eigen::Matrix3d V =
      Eigen::Matrix3d::Identity() + c.one_minus_cos_over_t2 * W + c.t_minus_sin_over_t3 * W2;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Matrix3d::Identity() + c.sin_t_over_t * W + c.one_minus_cos_over_t2 * W2;
  T.translation() = V * v;
  return T;
}

Vector6d se3_log(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d w = so3_log(T.linear());
  const double t = w.norm();
  // V^-1 = I - hat(w)/2 + (1/t^2)(1 - t sin t / (2 (1 - cos t))) hat(w)^2, where
  // t sin t / (2 (1 - cos t)) = (t/2) / tan(t/2) avoids the cancellation in 1 - cos t.
  double k = 0.0;
  if (t < kSmallAngle) {
    k = 1.0 / 12.0 + t * t / 720.0;
  } else {
    const double half = 0.5 * t;
    k = (1.0 - half / std::tan(half)) / (t * t);
  }
  const Eigen::Matrix3d W = hat(w);
  const Eigen::Matrix3d V_inv = Eigen::Matrix3d::Identity() - 0.5 * W + k * W * W;
  Vector6d xi;
  xi.head<3>() = V_inv * T.translation();
  xi.tail<3>() = w;
  return xi;
}

Matrix6d adjoint(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  Matrix6d Ad = Matrix6d::Zero();
  Ad.topLeftCorner<3, 3>() = R;
  Ad.topRightCorner<3, 3>() = hat(Eigen::Vector3d(T.translation())) * R;
  Ad.bottomRightCorner<3, 3>() = R;
  return Ad;
}

Eigen::Isometry3d from_translation_rotvec(const Eigen::Vector3d& t, const Eigen::Vector3d& rotvec) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = so3_exp(rotvec);
  T.translation() = t;
  return T;
}

bool is_finite(const Eigen::Isometry3d& T) {
  const Eigen::Matrix4d& M = T.matrix();
  if (!M.allFinite()) return false;
  if (M.row(3) != Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0)) return false;
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const double orthogonality_error =
      (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality_error > 1e-6) return false;
  return std::abs(R.determinant() - 1.0) <= 1e-6;
}

}  // namespace vigor::geometry
