// Motion fields (eqs. 7-8) against finite differences of the projection.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vigor/geometry/se3.hpp"
#include "vigor/edge_tracker/motion_field.hpp"
#include "vigor/edge_tracker/node_sampler.hpp"

namespace vigor::edge_tracker {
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

// The node's row (eqs. 7-8 along the normal) against finite differences of the projection's
// motion along that normal, and the normal against the finite-difference image tangent.
TEST(MotionField, NodeRowIsTheDerivativeOfTheImageMotionAlongTheEdgeNormal) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const Eigen::Isometry3d camera_from_object =
      geometry::from_translation_rotvec({0.02, -0.03, 0.5}, {0.3, -0.2, 0.4});
  for (const CameraIntrinsics& k : cameras()) {
    const CameraModel camera(k);
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Vector3d X(u(rng), u(rng), u(rng));
      const Eigen::Vector3d d = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      NodeProjection p;
      ASSERT_TRUE(project_node(camera, camera_from_object, X, d, p));
      EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
      // The normal is the image tangent turned by +90 deg.
      Eigen::Vector2d ahead, behind;
      ASSERT_TRUE(camera.project(camera_from_object * (X + 1e-6 * d), ahead));
      ASSERT_TRUE(camera.project(camera_from_object * (X - 1e-6 * d), behind));
      const Eigen::Vector2d tangent = (ahead - behind).normalized();
      EXPECT_NEAR(p.normal.x(), -tangent.y(), 1e-6) << geometry::to_string(k.distortion_model);
      EXPECT_NEAR(p.normal.y(), tangent.x(), 1e-6) << geometry::to_string(k.distortion_model);
      const double h = 1e-7;
      for (int i = 0; i < 6; ++i) {
        geometry::Vector6d e = geometry::Vector6d::Zero();
        e(i) = h;
        Eigen::Vector2d plus, minus;
        ASSERT_TRUE(camera.project(camera_from_object * geometry::se3_exp(e) * X, plus));
        ASSERT_TRUE(camera.project(camera_from_object * geometry::se3_exp(-e) * X, minus));
        const double numeric = p.normal.dot(plus - minus) / (2 * h);
        EXPECT_NEAR(numeric, p.row(i), 1e-4 * (1 + std::abs(p.row(i))))
            << geometry::to_string(k.distortion_model) << " generator " << i;
      }
      // The same row as the full motion fields projected on the normal.
      Eigen::Vector2d pixel;
      Matrix26d L;
      ASSERT_TRUE(pose_motion_fields(camera, camera_from_object, X, pixel, L));
      EXPECT_LT((p.normal.transpose() * L - p.row).norm(), 1e-9 * (1 + p.row.norm()));
      EXPECT_EQ(pixel, p.pixel);
    }
  }
}

TEST(MotionField, IntrinsicsRowIsTheDerivativeAlongTheNormal) {
  for (const CameraIntrinsics& k : cameras()) {
    const CameraModel camera(k);
    const Eigen::Vector3d p(0.07, -0.04, 0.45);
    const Eigen::Vector2d n = Eigen::Vector2d(0.6, -0.8);
    Eigen::Vector2d pixel;
    ASSERT_TRUE(camera.project(p, pixel));
    const Eigen::RowVector4d row = intrinsics_row(k, pixel, n);
    const double h = 1e-4;
    for (int i = 0; i < 4; ++i) {
      Eigen::Vector4d e = Eigen::Vector4d::Zero();
      e(i) = h;
      Eigen::Vector2d plus, minus;
      ASSERT_TRUE(CameraModel(with_intrinsics_step(k, e)).project(p, plus));
      ASSERT_TRUE(CameraModel(with_intrinsics_step(k, -e)).project(p, minus));
      EXPECT_NEAR(n.dot(plus - minus) / (2 * h), row(i), 1e-7) << i;
    }
  }
}

TEST(MotionField, EdgeSeenEndOnHasNoNormal) {
  const CameraModel camera(CameraIntrinsics{});
  const Eigen::Isometry3d E = geometry::from_translation_rotvec({0.0, 0.0, 0.5}, {0, 0, 0});
  const Eigen::Vector3d X(0.03, -0.02, 0.0);
  // Along the line of sight through X: its image is a point.
  const Eigen::Vector3d sight = (E * X).normalized();
  NodeProjection p;
  EXPECT_FALSE(project_node(camera, E, X, sight, p));
  Eigen::Vector2d n;
  Eigen::Vector2d pixel;
  Matrix23d J;
  ASSERT_TRUE(camera.project_with_jacobian(E * X, pixel, J));
  EXPECT_FALSE(projected_edge_normal(J, 5.0 * sight, n));  // whatever the direction's length
  // A hair off the line of sight still has one.
  const Eigen::Vector3d off = (sight + 1e-6 * Eigen::Vector3d::UnitX()).normalized();
  EXPECT_TRUE(project_node(camera, E, X, off, p));
  EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
}

TEST(MotionField, SamplerNormalsAreTheSolversAtTheSamplingPose) {
  // The sampler and the solver's edge term both take normals from projected_edge_normal(): a
  // node's normal is the one project_node() gives at the pose it was sampled at.
  for (const CameraIntrinsics& k : cameras()) {
    const CameraModel camera(k);
    const Eigen::Isometry3d E =
        geometry::from_translation_rotvec({0.01, 0.02, 0.6}, {0.4, -0.3, 0.2});
    const ModelSegment segment{3, {-0.1, 0.05, 0.02}, {0.12, -0.04, 0.08}};
    const auto nodes = NodeSampler().sample({segment}, E, camera);
    ASSERT_GT(nodes.size(), 5u) << geometry::to_string(k.distortion_model);
    for (const TrackingNode& node : nodes) {
      NodeProjection p;
      ASSERT_TRUE(project_node(camera, E, node.point_object, node.direction_object, p));
      EXPECT_LT((p.pixel - node.pixel).norm(), 1e-9);
      EXPECT_LT((p.normal - node.normal).norm(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace vigor::edge_tracker
