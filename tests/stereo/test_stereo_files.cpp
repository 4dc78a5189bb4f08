// The fixed-stereo configuration's files: the patch layout (a model file), the rig calibration
// and the registered image goal. Each is read back as written, and each bad file is refused
// with its name and the key at fault.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "stereo_fixture.hpp"
#include "vigor/geometry/se3.hpp"
#include "vigor/ibvs_servo/image_goal.hpp"
#include "vigor/stereo/patch_layout.hpp"
#include "vigor/stereo/rig_calibration.hpp"
#include "vigor/test/files.hpp"

namespace vigor::stereo {
namespace {

using test::error_of;
using test::write_temp_file;

TEST(PatchLayoutFile, TheCommittedLayoutIsUsable) {
  const PatchLayout layout = testing::default_layout();
  EXPECT_EQ(layout.size(), 4u);
  EXPECT_EQ(layout_problem(layout), "");
  EXPECT_NEAR(layout.normal.norm(), 1.0, 1e-12);
}

TEST(PatchLayoutFile, SymmetricLayoutIsRefused) {
  // A square: the patches could not be told apart.
  const std::string path = write_temp_file(
      "vigor_square_patches.yaml",
      "patches:\n  positions: [0,0,0, 0.1,0,0, 0.1,0.1,0, 0,0.1,0]\n  radius: 0.008\n"
      "  normal: [0,0,-1]\n");
  const std::string e = error_of([&] { load_patch_layout(path); });
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("too symmetric"), std::string::npos) << e;
}

TEST(PatchLayoutFile, BadFilesNameTheKey) {
  const std::string three =
      write_temp_file("vigor_three_patches.yaml",
                      "patches:\n  positions: [0,0,0, 0.1,0,0, 0.03,0.12,0]\n  radius: 0.008\n"
                      "  normal: [0,0,-1]\n");
  EXPECT_NE(error_of([&] { load_patch_layout(three); }).find("at least 4"), std::string::npos);
  const std::string ragged =
      write_temp_file("vigor_ragged_patches.yaml",
                      "patches:\n  positions: [0,0,0, 0.1,0,0, 0.03,0.12,0, 0.2]\n  radius: 0.008\n"
                      "  normal: [0,0,-1]\n");
  EXPECT_NE(error_of([&] { load_patch_layout(ragged); }).find("triples"), std::string::npos);
  const std::string no_radius = write_temp_file(
      "vigor_noradius_patches.yaml",
      "patches:\n  positions: [0,0,0, 0.1,0,0, 0.03,0.12,0, 0.2,0.3,0.01]\n  normal: [0,0,-1]\n");
  EXPECT_NE(error_of([&] { load_patch_layout(no_radius); }).find("patches.radius: missing"),
            std::string::npos);
  const std::string typo = write_temp_file(
      "vigor_typo_patches.yaml",
      "patches:\n  positions: [0,0,0, 0.1,0,0, 0.03,0.12,0, 0.2,0.3,0.01]\n  radius: 0.008\n"
      "  normal: [0,0,-1]\n  radious: 2\n");
  const std::string e = error_of([&] { load_patch_layout(typo); });
  EXPECT_NE(e.find("radious"), std::string::npos) << e;
  EXPECT_NE(e.find(".yaml:5:"), std::string::npos) << e;  // its line
}

CameraCalibration some_camera(const std::string& name) {
  CameraCalibration c;
  c.name = name;
  c.intrinsics.width = 1024;
  c.intrinsics.height = 768;
  c.intrinsics.fx = 1801.5;
  c.intrinsics.fy = 1799.25;
  c.intrinsics.cx = 512.25;
  c.intrinsics.cy = 383.0;
  c.intrinsics.distortion_model = geometry::DistortionModel::kPlumbBob;
  c.intrinsics.distortion = {-0.01, 0.002, 0, 0, 0};
  c.base_from_camera = geometry::from_translation_rotvec({2.3, -0.2, 1.1}, {0.3, -1.2, 1.9});
  c.residual_rms_px = 0.021;
  c.points = 240;
  c.std_translation = {1e-4, 2e-4, 3e-4};
  c.std_rotation = {1e-5, 2e-5, 3e-5};
  c.std_focal = {0.5, 0.6};
  c.std_principal_point = {0.7, 0.8};
  return c;
}

TEST(RigCalibrationFile, RoundTrips) {
  RigCalibration rig;
  rig.cameras = {some_camera("left"), some_camera("right")};
  rig.cameras[1].base_from_camera.translation().x() = 2.7;
  const std::string path = (std::filesystem::temp_directory_path() / "vigor_rig.yaml").string();
  save_rig_calibration(path, rig, "test");
  const RigCalibration back = load_rig_calibration(path);
  ASSERT_EQ(back.cameras.size(), 2u);
  const CameraCalibration* right = back.find("right");
  ASSERT_NE(right, nullptr);
  EXPECT_EQ(back.find("middle"), nullptr);
  EXPECT_DOUBLE_EQ(right->intrinsics.fx, 1801.5);
  EXPECT_DOUBLE_EQ(right->intrinsics.distortion[1], 0.002);
  EXPECT_LT((right->base_from_camera.matrix() - rig.cameras[1].base_from_camera.matrix()).norm(),
            1e-9);
  EXPECT_DOUBLE_EQ(right->residual_rms_px, 0.021);
  EXPECT_EQ(right->points, 240);
  EXPECT_DOUBLE_EQ(right->std_translation.z(), 3e-4);
}

TEST(RigCalibrationFile, MissingOrBadValuesNameTheKey) {
  const std::string missing = write_temp_file("vigor_rig_missing.yaml",
                                              "cameras:\n  left:\n    image_size: [1024, 768]\n"
                                              "    intrinsics: [1800, 1800, 511.5, 383.5]\n");
  const std::string e = error_of([&] { load_rig_calibration(missing); });
  EXPECT_NE(e.find("cameras.left.base_from_camera.translation: missing"), std::string::npos) << e;
  const std::string negative =
      write_temp_file("vigor_rig_negative.yaml",
                      "cameras:\n  left:\n    image_size: [1024, 768]\n    intrinsics: [-1800, "
                      "1800, 511.5, 383.5]\n"
                      "    base_from_camera: {translation: [0, 0, 0], rotation: [0, 0, 0]}\n"
                      "    residual_rms_px: 0.1\n    points: 100\n");
  const std::string e2 = error_of([&] { load_rig_calibration(negative); });
  EXPECT_NE(e2.find("cameras.left.intrinsics"), std::string::npos) << e2;
  EXPECT_NE(error_of([&] { load_rig_calibration("/nonexistent/rig.yaml"); }).find("cannot read"),
            std::string::npos);
}

TEST(ImageGoalFile, RoundTripsAndRefusesBadIds) {
  ibvs_servo::ImageGoal goal;
  goal.cameras["left"] = {{1, {100.25, 200.5}}, {2, {300, 400}}, {3, {10, 20}}};
  goal.cameras["right"] = {{1, {110.25, 210.5}}, {4, {5, 6}}, {3, {11, 21}}};
  goal.calibration_hash = "abc";
  goal.taught_at_ns = 123456789;
  const std::string path = (std::filesystem::temp_directory_path() / "vigor_goal.yaml").string();
  ibvs_servo::save_image_goal(path, goal);
  const auto back = ibvs_servo::load_image_goal(path);
  EXPECT_EQ(back.calibration_hash, "abc");
  EXPECT_EQ(back.cameras.at("right").at(4), Eigen::Vector2d(5, 6));
  EXPECT_EQ(back.cameras.at("left").at(1), Eigen::Vector2d(100.25, 200.5));
  const std::string bad = write_temp_file(
      "vigor_goal_bad.yaml", "cameras:\n  left: {ids: [1, 0.5], pixels: [1, 2, 3, 4]}\n");
  EXPECT_NE(error_of([&] { ibvs_servo::load_image_goal(bad); }).find("is not an id (1..64)"),
            std::string::npos);
  const std::string odd = write_temp_file("vigor_goal_odd.yaml",
                                          "cameras:\n  left: {ids: [1, 2], pixels: [1, 2, 3]}\n");
  EXPECT_NE(error_of([&] { ibvs_servo::load_image_goal(odd); }).find("cameras.left"),
            std::string::npos);
}

}  // namespace
}  // namespace vigor::stereo
