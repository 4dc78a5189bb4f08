// What surrounds the goal computation: the reference file (round trip, refusals naming the
// file and key), the averaging window (refused while something moves), the workpiece monitor
// (the goal withdrawn once the workpiece is seen elsewhere) and the reachability check.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "vigor/goal_transfer/observation_window.hpp"
#include "vigor/goal_transfer/reachability.hpp"
#include "vigor/goal_transfer/reference_file.hpp"
#include "vigor/goal_transfer/workpiece_monitor.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/stereo/rig_calibration.hpp"
#include "vigor/test/files.hpp"

namespace vigor::goal_transfer {
namespace {

using test::error_of;
using test::write_temp_file;

const std::array<std::string, 2> kCameras = {"left", "right"};

TEST(ReferenceFile, RoundTripsAndNamesTheFileAndKeyOfAMistake) {
  Reference r;
  r.observation.targets[0] = {{0, {10.5, 20.25}}, {7, {30, 40}}};
  r.observation.targets[1] = {{0, {11.5, 21.25}}, {7, {31, 41}}};
  r.observation.effector[0] = {{1, {100, 200}}, {2, {110, 210}}};
  r.observation.effector[1] = {{1, {101, 201}}, {3, {111, 211}}};
  r.targets_file_hash = "t123";
  r.patches_file_hash = "p456";
  r.taken_at_ns = 42;
  const std::string path = (std::filesystem::temp_directory_path() / "vigor_ref.yaml").string();
  save_reference(path, kCameras, r);
  const Reference back = load_reference(path, kCameras);
  EXPECT_EQ(back.observation.targets[1].at(7), Eigen::Vector2d(31, 41));
  EXPECT_EQ(back.observation.effector[1].at(3), Eigen::Vector2d(111, 211));
  EXPECT_EQ(back.targets_file_hash, "t123");
  EXPECT_EQ(back.patches_file_hash, "p456");
  EXPECT_EQ(back.taken_at_ns, 42);

  const std::string odd =
      write_temp_file("vigor_ref_odd.yaml",
                      "cameras:\n  left:\n    targets: {ids: [1, 2], pixels: [1, 2, 3]}\n"
                      "    effector: {ids: [1], pixels: [1, 2]}\n  right:\n    targets: {ids: [1], "
                      "pixels: [1, 2]}\n"
                      "    effector: {ids: [1], pixels: [1, 2]}\n");
  const std::string why = error_of([&] { load_reference(odd, kCameras); });
  EXPECT_NE(why.find(odd), std::string::npos) << why;
  EXPECT_NE(why.find("cameras.left.targets"), std::string::npos) << why;
  const std::string no_right =
      write_temp_file("vigor_ref_noright.yaml",
                      "cameras:\n  left:\n    targets: {ids: [1], pixels: [1, 2]}\n"
                      "    effector: {ids: [1], pixels: [1, 2]}\n");
  EXPECT_NE(error_of([&] { load_reference(no_right, kCameras); }).find("cameras.right"),
            std::string::npos);
}

StereoObservation observation_at(double shift) {
  StereoObservation o;
  for (std::size_t c = 0; c < 2; ++c) {
    o.targets[c] = {{0, {100 + shift, 100}}, {1, {200 + shift, 150}}, {2, {300 + shift, 120}}};
    o.effector[c] = {{1, {500, 400}}};
  }
  return o;
}

TEST(ObservationWindow, AveragesAndRefusesWhileSomethingMoves) {
  ObservationWindow still(4, 0.3);
  for (double s : {0.0, 0.1, -0.1, 0.0}) still.push(observation_at(s));
  ASSERT_TRUE(still.full());
  std::string why;
  const auto mean = still.mean(&why);
  ASSERT_TRUE(mean) << why;
  EXPECT_NEAR(mean->targets[0].at(1).x(), 200, 1e-9);
  ObservationWindow moving(4, 0.3);
  for (double s : {0.0, 0.5, 1.0, 1.5}) moving.push(observation_at(s));
  EXPECT_FALSE(moving.mean(&why));
  EXPECT_NE(why.find("moved"), std::string::npos) << why;
}

TEST(WorkpieceMonitor, WithdrawsTheGoalOnceTheWorkpieceIsSeenElsewhere) {
  WorkpieceMonitor monitor({1.0, 3, 3});
  monitor.reset(observation_at(0).targets);
  EXPECT_FALSE(monitor.update(observation_at(0.3).targets).moved);  // noise
  EXPECT_FALSE(monitor.update(observation_at(2).targets).moved);
  EXPECT_FALSE(monitor.update(observation_at(2).targets).moved);
  const WorkpieceVerdict v = monitor.update(observation_at(2).targets);
  EXPECT_TRUE(v.judged);
  EXPECT_TRUE(v.moved);
  EXPECT_NEAR(v.median_px, 2, 1e-9);
  EXPECT_TRUE(monitor.update(observation_at(0).targets).moved) << "latched until a new goal";
  // Hidden targets are not judged.
  monitor.reset(observation_at(0).targets);
  std::array<PixelsById, 2> two = {PixelsById{{0, {150, 100}}}, PixelsById{{1, {250, 150}}}};
  const WorkpieceVerdict hidden = monitor.update(two);
  EXPECT_FALSE(hidden.judged);
}

struct Rig {
  stereo::RigCalibration calibration = stereo::load_rig_calibration(
      std::string(VIGOR_SOURCE_DIR) + "/deploy/config/fixed-stereo-rig-calibration.yaml");
  stereo::PatchLayout layout = stereo::load_patch_layout(std::string(VIGOR_SOURCE_DIR) +
                                                         "/deploy/models/effector_patches.yaml");
  std::vector<geometry::CameraModel> models;
  std::array<stereo::CameraView, 2> views;
  Rig() {
    for (const auto& name : kCameras) models.emplace_back(calibration.find(name)->intrinsics);
    for (std::size_t c = 0; c < 2; ++c) {
      views[c] = {&models[c], calibration.find(kCameras[c])->camera_from_base()};
    }
  }
  std::array<PixelsById, 2> goal_seen_at(const kinematics::JointVector& q) const {
    const auto arm = kinematics::rx90_model();
    std::array<PixelsById, 2> out;
    for (std::size_t c = 0; c < 2; ++c) {
      for (std::size_t k = 0; k < layout.size(); ++k) {
        Eigen::Vector2d px;
        models[c].project(views[c].camera_from_base * arm.base_from_flange(q) * layout.positions[k],
                          px);
        out[c][stereo::PatchLayout::id_of(k)] = px;
      }
    }
    return out;
  }
};

TEST(Reachability, AGoalTheArmCanReachGivesItsJoints) {
  const Rig rig;
  const auto arm = kinematics::rx90_model();
  const kinematics::JointVector q_goal = kinematics::rx90_ready_joints();
  kinematics::JointVector q_now = q_goal;
  q_now += (kinematics::JointVector() << 0.1, -0.08, 0.1, 0.1, -0.1, 0.15).finished();
  const Reachability r =
      check_reachability(rig.goal_seen_at(q_goal), rig.views, rig.layout, arm, q_now);
  ASSERT_TRUE(r.reachable) << r.reason;
  ASSERT_TRUE(r.joints);
  // The committed calibration is a calibration: a fraction of a degree off, not exact.
  EXPECT_LT((*r.joints - q_goal).cwiseAbs().maxCoeff(), 0.01);
}

TEST(Reachability, AGoalNearAJointLimitIsRefusedWithTheJoint) {
  const Rig rig;
  auto description = kinematics::rx90_model().description();
  const kinematics::JointVector q_goal = kinematics::rx90_ready_joints();
  description.limits.upper(4) = q_goal(4) + 0.01;  // joint 5 nearly at its limit there
  const kinematics::ArmModel arm(description);
  const Reachability r =
      check_reachability(rig.goal_seen_at(q_goal), rig.views, rig.layout, arm, q_goal);
  EXPECT_FALSE(r.reachable);
  EXPECT_NE(r.reason.find("joint 5"), std::string::npos) << r.reason;
}

TEST(Reachability, AGoalThatDeformsTheEffectorIsRefused) {
  const Rig rig;
  auto goal = rig.goal_seen_at(kinematics::rx90_ready_joints());
  for (auto& [id, px] : goal[0]) px.x() += id * 15.0;  // left goal points spread apart
  const Reachability r = check_reachability(goal, rig.views, rig.layout, kinematics::rx90_model(),
                                            kinematics::rx90_ready_joints());
  EXPECT_FALSE(r.reachable);
  EXPECT_NE(r.reason.find("do not fit the effector"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace vigor::goal_transfer
