// Property tests of the SE(3) maps over many random twists (Sophus' LieGroupTests in spirit).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "vigor/geometry/se3.hpp"

namespace vigor::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

// Random twists of mixed scale: tiny, ordinary, and rotations near pi.
std::vector<Vector6d> random_twists(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Vector6d> out;
  for (int i = 0; i < count; ++i) {
    Vector6d xi;
    for (int k = 0; k < 6; ++k) xi(k) = gauss(rng);
    Eigen::Vector3d w = xi.tail<3>().normalized();
    double angle = 0;
    switch (i % 4) {
      case 0: angle = 1e-9 * uniform(rng); break;            // near zero
      case 1: angle = kPi * uniform(rng) * 0.999; break;     // anything below pi
      case 2: angle = kPi - 1e-7 * uniform(rng); break;      // near pi
      case 3: angle = 1e-3 * uniform(rng); break;            // small
    }
    xi.tail<3>() = angle * w;
    out.push_back(xi);
  }
  return out;
}

Eigen::Matrix4d matrix_exp_series(const Eigen::Matrix4d& X) {
  // Scaling and squaring of the Taylor series: an independent reference for se3_exp.
  Eigen::Matrix4d A = X / 1024.0;
  Eigen::Matrix4d term = Eigen::Matrix4d::Identity(), sum = Eigen::Matrix4d::Identity();
  for (int k = 1; k < 20; ++k) {
    term = term * A / k;
    sum += term;
  }
  for (int k = 0; k < 10; ++k) sum = sum * sum;
  return sum;
}

TEST(Se3, GeneratorsAreHatOfUnitTwistsWithStandardSign) {
  for (int i = 0; i < 6; ++i) {
    Vector6d e = Vector6d::Zero();
    e(i) = 1;
    EXPECT_TRUE(generator(i).isApprox(hat(e)));
    EXPECT_TRUE(vee(generator(i)).isApprox(e));
  }
  // G_4 = hat(e_x) has -1 at row 2, column 3 (1-based): the paper prints the opposite sign.
  EXPECT_EQ(generator(3)(1, 2), -1.0);
  EXPECT_EQ(generator(3)(2, 1), 1.0);
  EXPECT_EQ(generator(0)(0, 3), 1.0);
  EXPECT_THROW(generator(6), std::out_of_range);
  EXPECT_THROW(generator(-1), std::out_of_range);
}

TEST(Se3, HatIsCrossProductAndVeeInvertsHat) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.5);
  EXPECT_TRUE((hat(a) * b).isApprox(a.cross(b)));
  for (const Vector6d& xi : random_twists(100, 1)) {
    EXPECT_TRUE(vee(hat(xi)).isApprox(xi, 1e-15) || (vee(hat(xi)) - xi).norm() < 1e-15);
    Eigen::Matrix4d sum = Eigen::Matrix4d::Zero();
    for (int i = 0; i < 6; ++i) sum += xi(i) * generator(i);
    EXPECT_TRUE(sum.isApprox(hat(xi)) || (sum - hat(xi)).norm() < 1e-15);
  }
}

TEST(Se3, ExpMatchesMatrixExponentialSeries) {
  for (const Vector6d& xi : random_twists(200, 2)) {
    const Eigen::Matrix4d expected = matrix_exp_series(hat(xi));
    EXPECT_LT((se3_exp(xi).matrix() - expected).cwiseAbs().maxCoeff(), 1e-9) << xi.transpose();
  }
}

TEST(Se3, LogOfExpIsIdentityBelowPi) {
  for (const Vector6d& xi : random_twists(400, 3)) {
    const Vector6d back = se3_log(se3_exp(xi));
    const double angle = xi.tail<3>().norm();
    // Near pi the rotation's axis is determined by the symmetric part: conditioning ~ 1e-8 /
    // (pi - t) of the translation part is the best possible; elsewhere we ask for 1e-10.
    const double tol = angle > kPi - 1e-6 ? 1e-6 : 1e-10;
    EXPECT_LT((back - xi).norm(), tol * (1 + xi.norm())) << xi.transpose() << " angle " << angle;
  }
}

TEST(Se3, ExpOfLogIsIdentityForRandomPoses) {
  std::mt19937 rng(4);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    Eigen::Quaterniond q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
    q.normalize();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q.toRotationMatrix();
    T.translation() = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Isometry3d back = se3_exp(se3_log(T));
    EXPECT_LT((back.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LE(se3_log(T).tail<3>().norm(), kPi + 1e-12);
  }
}

TEST(So3, LogNearZeroAndNearPi) {
  // Exactly identity, and exactly pi about each axis (the skew part is zero there).
  EXPECT_EQ(so3_log(Eigen::Matrix3d::Identity()).norm(), 0.0);
  const std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                             Eigen::Vector3d::UnitZ(),
                                             Eigen::Vector3d(1, 1, 1).normalized()};
  for (const Eigen::Vector3d& axis : axes) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(kPi, axis).toRotationMatrix();
    const Eigen::Vector3d w = so3_log(R);
    EXPECT_NEAR(w.norm(), kPi, 1e-12);
    EXPECT_NEAR(std::abs(w.normalized().dot(axis)), 1.0, 1e-12);
    EXPECT_LT((so3_exp(w) - R).cwiseAbs().maxCoeff(), 1e-12);
    for (const double eps : {1e-12, 1e-9, 1e-6, 1e-3}) {
      const Eigen::Vector3d near_pi = (kPi - eps) * axis;
      EXPECT_LT((so3_log(so3_exp(near_pi)) - near_pi).norm(), 1e-9) << eps;
      const Eigen::Vector3d near_zero = eps * axis;
      EXPECT_LT((so3_log(so3_exp(near_zero)) - near_zero).norm(), 1e-15 + 1e-12 * eps) << eps;
    }
  }
  // Beyond pi/2, where eq. 15's arcsine is wrong, the full log is right.
  const Eigen::Vector3d w(0.0, 2.5, 0.0);
  EXPECT_LT((so3_log(so3_exp(w)) - w).norm(), 1e-12);
}

TEST(Se3, AdjointConjugatesTheExponential) {
  const auto twists = random_twists(200, 5);
  for (size_t i = 0; i + 1 < twists.size(); i += 2) {
    const Eigen::Isometry3d T = se3_exp(twists[i]);
    const Vector6d& xi = twists[i + 1];
    const Eigen::Matrix4d lhs = se3_exp(adjoint(T) * xi).matrix();
    const Eigen::Matrix4d rhs = (T * se3_exp(xi) * T.inverse()).matrix();
    EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-8);
    // And on the algebra: hat(Ad_T xi) = T hat(xi) T^-1.
    EXPECT_LT((hat(Vector6d(adjoint(T) * xi)) - T.matrix() * hat(xi) * T.inverse().matrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-10);
  }
}

TEST(Se3, GeneratorsAreTheDerivativesOfExpAtIdentity) {
  const double h = 1e-6;
  for (int i = 0; i < 6; ++i) {
    Vector6d e = Vector6d::Zero();
    e(i) = h;
    const Eigen::Matrix4d derivative =
        (se3_exp(e).matrix() - se3_exp(Vector6d(-e)).matrix()) / (2 * h);
    EXPECT_LT((derivative - generator(i)).cwiseAbs().maxCoeff(), 1e-9) << "generator " << i;
  }
}

TEST(Se3, FromTranslationRotvecAndValidity) {
  const Eigen::Vector3d t(0.1, 0.2, 0.3), r(0.0, 0.0, kPi / 2);
  const Eigen::Isometry3d T = from_translation_rotvec(t, r);
  EXPECT_TRUE(T.translation().isApprox(t));
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(is_finite(T));

  Eigen::Isometry3d bad = T;
  bad.matrix()(0, 3) = std::nan("");
  EXPECT_FALSE(is_finite(bad));
  bad = T;
  bad.matrix()(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(is_finite(bad));
  bad = T;
  bad.linear() *= 1.01;  // not orthonormal
  EXPECT_FALSE(is_finite(bad));
  bad = T;
  bad.linear() = -bad.linear();  // orthogonal but a reflection
  EXPECT_FALSE(is_finite(bad));
}

}  // namespace
}  // namespace vigor::geometry
