#include <gtest/gtest.h>

#include "vigor/geometry/se3.hpp"
#include "vigor/edge_tracker/initialiser.hpp"

namespace vigor::edge_tracker {
namespace {

using geometry::CameraIntrinsics;
using geometry::CameraModel;

const std::vector<Eigen::Vector3d> kCorners = {
    {0, 0, 0}, {0.2, 0, 0}, {0.2, 0.1, 0}, {0, 0.1, 0}, {0.05, 0.05, 0.08}, {0.15, 0.02, 0.05}};

std::vector<Eigen::Vector2d> project_all(const CameraModel& camera, const Eigen::Isometry3d& E,
                                         const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : points) {
    Eigen::Vector2d pixel;
    camera.project(E * p, pixel);
    out.push_back(pixel);
  }
  return out;
}

TEST(Initialiser, RecoversPoseFromCorrespondencesWithDistortion) {
  CameraIntrinsics k;
  k.distortion_model = geometry::DistortionModel::kEquidistant;
  k.distortion = {0.02, -0.01, 0.003, -0.001};
  const CameraModel camera(k);
  const Eigen::Isometry3d truth =
      geometry::from_translation_rotvec({-0.08, -0.03, 0.55}, {2.8, 0.3, -0.2});
  for (const size_t n : {4ul, 6ul}) {
    std::vector<Eigen::Vector3d> points(kCorners.begin(), kCorners.begin() + n);
    const PnpResult r = pose_from_correspondences(project_all(camera, truth, points), points, camera);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_LT((r.camera_from_object.translation() - truth.translation()).norm(), 1e-6) << n;
    EXPECT_LT(geometry::so3_log(r.camera_from_object.linear() * truth.linear().transpose()).norm(),
              1e-6);
    EXPECT_LT(r.rms_px, 1e-4);
  }
}

TEST(Initialiser, RejectsTooFewMismatchedOrInconsistentInput) {
  const CameraModel camera(CameraIntrinsics{});
  const Eigen::Isometry3d truth = geometry::from_translation_rotvec({0, 0, 0.5}, {3.0, 0, 0});
  auto pixels = project_all(camera, truth, kCorners);
  EXPECT_NE(pose_from_correspondences({pixels.begin(), pixels.begin() + 3},
                                      {kCorners.begin(), kCorners.begin() + 3}, camera)
                .reason.find("at least 4"),
            std::string::npos);
  EXPECT_FALSE(pose_from_correspondences(pixels, {kCorners.begin(), kCorners.begin() + 5}, camera).ok);
  std::swap(pixels[0], pixels[2]);  // a wrong pairing
  const PnpResult bad = pose_from_correspondences(pixels, kCorners, camera);
  EXPECT_FALSE(bad.ok);
  EXPECT_FALSE(bad.reason.empty());
  pixels[0].x() = std::nan("");
  EXPECT_NE(pose_from_correspondences(pixels, kCorners, camera).reason.find("not finite"),
            std::string::npos);
}

}  // namespace
}  // namespace vigor::edge_tracker
