// Motion fields (eqs. 7-8) against finite differences of the projection.
#include <gtest/gtest.h>

#include <random>

#include "vigor/geometry/se3.hpp"
#include "vigor/tracking/motion_field.hpp"

namespace vigor::tracking {
namespace {

using geometry::CameraIntrinsics;
using geometry::CameraModel;
using geometry::DistortionModel;

std::vector<CameraIntrinsics> cameras() {
  std::vector<CameraIntrinsics> out(4);
  out[1].distortion_model = DistortionModel::kPlumbBob;
  out[1].distortion = {-0.25, 0.1, 0.001, -0.002, 0.01};
  out[2].distortion_model = DistortionModel::kRationalPolynomial;
  out[2].distortion = {-0.2, 0.08, 0.001, -0.001, 0.01, 0.05, -0.01, 0.002};
  out[3].distortion_model = DistortionModel::kEquidistant;
  out[3].distortion = {-0.03, 0.01, -0.002, 0.0005};
  out[0].skew = 0.7;
  return out;
}

TEST(MotionField, PoseFieldsAreDerivativesOfProjectionUnderRightMultipliedGenerators) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const Eigen::Isometry3d camera_from_object =
      geometry::from_translation_rotvec({0.02, -0.03, 0.5}, {0.3, -0.2, 0.4});
  for (const CameraIntrinsics& k : cameras()) {
    const CameraModel camera(k);
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Vector3d X(u(rng), u(rng), u(rng));
      Eigen::Vector2d pixel;
      Matrix26d L;
      ASSERT_TRUE(pose_motion_fields(camera, camera_from_object, X, pixel, L));
      const double h = 1e-7;
      for (int i = 0; i < 6; ++i) {
        geometry::Vector6d e = geometry::Vector6d::Zero();
        e(i) = h;
        Eigen::Vector2d plus, minus;
        // eq. 12's side: E exp(h G_i)
        ASSERT_TRUE(camera.project(camera_from_object * geometry::se3_exp(e) * X, plus));
        ASSERT_TRUE(camera.project(camera_from_object * geometry::se3_exp(-e) * X, minus));
        const Eigen::Vector2d numeric = (plus - minus) / (2 * h);
        EXPECT_LT((numeric - L.col(i)).norm(), 1e-4 * (1 + L.col(i).norm()))
            << geometry::to_string(k.distortion_model) << " generator " << i;
      }
    }
  }
}

TEST(MotionField, PinholeFieldsMatchEquation8WithCorrectedSign) {
  // Without distortion, L_i = (u'/w - u w'/w^2, v'/w - v w'/w^2) with (u', v', w') = P G_i X.
  const CameraIntrinsics k;
  const CameraModel camera(k);
  const Eigen::Isometry3d E = geometry::from_translation_rotvec({0.05, 0.01, 0.6}, {0.1, 0.5, -0.2});
  const Eigen::Vector4d X(0.03, -0.07, 0.02, 1.0);
  Eigen::Matrix<double, 3, 4> P = k.K() * E.matrix().topRows<3>();  // P = K E
  const Eigen::Vector3d uvw = P * X;
  Eigen::Vector2d pixel;
  Matrix26d L;
  ASSERT_TRUE(pose_motion_fields(camera, E, X.head<3>(), pixel, L));
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d d = P * geometry::generator(i) * X;  // eq. 7
    const Eigen::Vector2d expected(d.x() / uvw.z() - uvw.x() * d.z() / (uvw.z() * uvw.z()),
                                   d.y() / uvw.z() - uvw.y() * d.z() / (uvw.z() * uvw.z()));
    EXPECT_LT((expected - L.col(i)).norm(), 1e-9) << i;
  }
}

TEST(MotionField, IntrinsicsFieldsAreDerivativesOfProjection) {
  for (const CameraIntrinsics& k : cameras()) {
    const CameraModel camera(k);
    const Eigen::Vector3d p(0.07, -0.04, 0.45);
    Matrix24d L;
    ASSERT_TRUE(intrinsics_motion_fields(camera, p, L));
    const double h = 1e-4;
    for (int i = 0; i < 4; ++i) {
      Eigen::Vector4d e = Eigen::Vector4d::Zero();
      e(i) = h;
      Eigen::Vector2d plus, minus;
      ASSERT_TRUE(CameraModel(with_intrinsics_step(k, e)).project(p, plus));
      ASSERT_TRUE(CameraModel(with_intrinsics_step(k, -e)).project(p, minus));
      EXPECT_LT(((plus - minus) / (2 * h) - L.col(i)).norm(), 1e-7) << i;
    }
  }
}

TEST(MotionField, BehindCameraIsRejected) {
  const CameraModel camera(CameraIntrinsics{});
  Eigen::Vector2d pixel;
  Matrix26d L;
  EXPECT_FALSE(pose_motion_fields(camera, Eigen::Isometry3d::Identity(), {0, 0, -1}, pixel, L));
}

}  // namespace
}  // namespace vigor::tracking
