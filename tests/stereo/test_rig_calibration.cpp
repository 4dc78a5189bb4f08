// The rig's calibration from the patches the robot shows (never the simulator's truth): rendered
// images with sensor noise, the patches identified in them, their base-frame positions from the
// forward kinematics; the solve must land within its own reported uncertainty of the truth.
// Then triangulation with the calibrated rig.
#include <gtest/gtest.h>

#include <random>

#include "stereo_fixture.hpp"
#include "vigor/geometry/se3.hpp"
#include "vigor/marker_tracker/patch_identifier.hpp"
#include "vigor/stereo/calibration_solver.hpp"
#include "vigor/stereo/triangulation.hpp"

namespace vigor::stereo {
namespace {

using testing::rig_config;
using testing::working_pose;

// The poses the robot shows the patches at: a grid around the working pose.
std::vector<kinematics::JointVector> calibration_poses(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<kinematics::JointVector> poses;
  for (int i = 0; i < n; ++i) {
    kinematics::JointVector q = working_pose();
    q(0) += 0.25 * u(rng);
    q(1) += 0.15 * u(rng);
    q(2) += 0.15 * u(rng);
    q(3) += 0.3 * u(rng);
    q(4) += 0.2 * u(rng);
    poses.push_back(q);
  }
  return poses;
}

std::vector<PatchCorrespondence> sightings(sim_camera::RigView& view, std::size_t camera,
                                           const std::vector<kinematics::JointVector>& poses) {
  const auto arm = kinematics::rx90_model();
  // The identification needs a camera model: a nominal lens (the datasheet), not the truth.
  geometry::CameraIntrinsics nominal = view.camera(camera).intrinsics;
  nominal.fx = nominal.fy = 1750;
  nominal.cx = 500;
  nominal.cy = 400;
  const geometry::CameraModel lens(nominal);
  marker_tracker::IdentifyOptions loose;
  loose.max_rms_px = 30;  // the nominal lens and a guessed pose: only the ordering matters
  loose.ambiguity_ratio = 1.5;
  std::vector<PatchCorrespondence> out;
  int sighting = 0;
  for (const auto& q : poses) {
    ++sighting;
    const cv::Mat image = view.render(camera, q);
    const auto blobs =
        marker_tracker::detect_blobs(image, cv::Rect(0, 0, image.cols, image.rows), {});
    const auto id = marker_tracker::identify_patches(blobs, view.patches(), lens, loose);
    if (!id) continue;
    for (std::size_t k = 0; k < view.patches().size(); ++k) {
      out.push_back({arm.base_from_flange(q) * view.patches().positions[k],
                     blobs[static_cast<std::size_t>(id->blob_of_patch[k])].centre, sighting});
    }
  }
  return out;
}

TEST(RigCalibration, LandsWithinItsOwnUncertaintyOfTheTruth) {
  auto view = sim_camera::RigView::from_config(rig_config({"render.noise_sigma=2"}));
  const auto poses = calibration_poses(24, 5);
  for (std::size_t c = 0; c < view.camera_count(); ++c) {
    const auto points = sightings(view, c, poses);
    ASSERT_GE(points.size(), 80u) << view.camera(c).name;
    const auto& k = view.camera(c).intrinsics;
    const CameraCalibration cal = calibrate_fixed_camera(view.camera(c).name, k.width, k.height, points);
    EXPECT_LT(cal.residual_rms_px, 0.1) << cal.name;
    const Eigen::Isometry3d truth = view.camera(c).base_from_camera.inverse();
    const Eigen::Isometry3d solved = cal.camera_from_base();
    const Eigen::Vector3d dt = solved.translation() - truth.translation();
    const Eigen::Vector3d dr =
        geometry::so3_log(solved.rotation()) - geometry::so3_log(truth.rotation());
    for (int i = 0; i < 3; ++i) {
      ASSERT_GT(cal.std_translation(i), 0) << cal.name;
      EXPECT_LT(std::abs(dt(i)), 4 * cal.std_translation(i)) << cal.name << " t" << i;
      EXPECT_LT(std::abs(dr(i)), 4 * cal.std_rotation(i)) << cal.name << " r" << i;
    }
    EXPECT_LT(std::abs(cal.intrinsics.fx - k.fx), 4 * cal.std_focal.x()) << cal.name;
    EXPECT_LT(std::abs(cal.intrinsics.cx - k.cx), 4 * cal.std_principal_point.x()) << cal.name;
    // And the uncertainty is small enough to be worth having.
    EXPECT_LT(dt.norm(), 0.005) << cal.name;
    EXPECT_LT(std::abs(cal.intrinsics.fx - k.fx), 5.0) << cal.name;
  }
}

TEST(RigCalibration, AMisidentifiedPoseIsLeftOut) {
  auto view = sim_camera::RigView::from_config(rig_config({"render.noise_sigma=2"}));
  auto points = sightings(view, 0, calibration_poses(16, 9));
  ASSERT_GE(points.size(), 40u);
  // One pose's patches 1 and 2 swapped, as a wrong identification would: the whole sighting
  // (its four patches) is left out.
  std::swap(points[8].pixel, points[9].pixel);
  ASSERT_EQ(points[8].sighting, points[11].sighting);
  const auto& k = view.camera(0).intrinsics;
  const CameraCalibration cal = calibrate_fixed_camera("left", k.width, k.height, points);
  EXPECT_EQ(cal.rejected, 4);
  EXPECT_LT(cal.residual_rms_px, 0.1);
  EXPECT_LT(std::abs(cal.intrinsics.fx - k.fx), 4 * cal.std_focal.x());
}

TEST(RigCalibration, PlanarPointsAreRefused) {
  std::vector<PatchCorrespondence> flat;
  for (int i = 0; i < 20; ++i) {
    flat.push_back({Eigen::Vector3d(0.1 * (i % 5), 0.1 * (i / 5), 0.3), Eigen::Vector2d(i, 2 * i)});
  }
  try {
    calibrate_fixed_camera("left", 1024, 768, flat);
    FAIL() << "planar points accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("plane"), std::string::npos) << e.what();
  }
  EXPECT_THROW(calibrate_fixed_camera("left", 1024, 768, {flat.begin(), flat.begin() + 5}),
               std::invalid_argument);
}

TEST(Triangulation, RecoversAPatchFromBothCameras) {
  const auto config = rig_config();
  const auto cameras = config.rig.cameras();
  std::vector<geometry::CameraModel> models;
  for (const auto& c : cameras) models.emplace_back(c.intrinsics);
  const Eigen::Vector3d point(0.55, 0.05, 0.3);
  std::vector<CameraView> views;
  std::vector<Eigen::Vector2d> pixels;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    views.push_back({&models[i], cameras[i].base_from_camera.inverse()});
    Eigen::Vector2d px;
    ASSERT_TRUE(models[i].project(views.back().camera_from_base * point, px));
    pixels.push_back(px + Eigen::Vector2d(0.02, -0.01) * (i ? 1 : -1));
  }
  const auto t = triangulate(views, pixels);
  ASSERT_TRUE(t);
  // 0.02 px at 2 m with f = 1800 and a 0.4 m baseline: well under a millimetre.
  EXPECT_LT((t->point_in_base - point).norm(), 5e-4);
  EXPECT_GT(t->rms_px, 0.005);
  EXPECT_FALSE(triangulate({views[0]}, {pixels[0]}));
}

}  // namespace
}  // namespace vigor::stereo
