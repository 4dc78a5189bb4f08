// The in-process cell (cell_loop.hpp) on the parameters of deploy/cell-eye-in-hand.yaml: it
// tracks from the commissioning pose, teaches, and servoes a small offset home in simulated time.
#include <gtest/gtest.h>

#include <cstdlib>

#include "cell_config.hpp"
#include "cell_loop.hpp"
#include "cell_protocol.hpp"
#include "vigor/kinematics/rx90.hpp"

using namespace vigor;

namespace {

std::string cell_file() {
  const char* dir = std::getenv("VIGOR_SOURCE_DIR");
  return std::string(dir ? dir : "/work/main") + "/deploy/cell-eye-in-hand.yaml";
}

}  // namespace

TEST(CellConfig, ReadsTheCellFilesParameters) {
  const experiments::CellLoopConfig c = experiments::load_cell_config(cell_file());
  EXPECT_DOUBLE_EQ(c.gateway.deadline_ms, 100);
  EXPECT_EQ(c.gateway.realtime_priority, 50);
  EXPECT_DOUBLE_EQ(c.gateway.move_speed_fraction, 0.01);
  EXPECT_DOUBLE_EQ(c.camera_rate_hz, 25);
  EXPECT_DOUBLE_EQ(c.camera_latency_ms, 20);
  EXPECT_DOUBLE_EQ(c.gains.max_angular_rad_s, 0.35);
  EXPECT_DOUBLE_EQ(c.gains.max_linear_m_s, 0.1);
  ASSERT_TRUE(c.tracker_camera_from_flange.has_value());  // prediction from the joints
  EXPECT_NEAR(c.tracker_camera_from_flange->translation().y(), 0.08, 1e-12);
  EXPECT_DOUBLE_EQ(c.tracker_intrinsics.fx, 800);
  ASSERT_TRUE(c.tracker_initial_pose.has_value());
  EXPECT_NEAR(c.tracker_initial_pose->translation().z(), 0.36464, 1e-9);
}

TEST(CellLoop, TeachesThenServoesASmallOffsetHome) {
  experiments::CellLoop cell(experiments::load_cell_config(cell_file()));
  experiments::settle_and_teach(cell, 1.0);
  const kinematics::JointVector q_target = cell.true_joints();

  // 1 deg on two joints: a few millimetres and about a degree at the flange.
  kinematics::JointVector q_start = q_target;
  q_start(0) += kinematics::deg(1);
  q_start(4) -= kinematics::deg(1);
  experiments::move_to(cell, q_start);
  const auto away = experiments::flange_difference(cell.arm(), q_target, cell.true_joints());
  EXPECT_GT(away.deg, 0.9);

  const experiments::HomingResult h = experiments::home(cell, experiments::HomingOptions{});
  ASSERT_TRUE(h.converged) << h.stop_reason;
  const auto home = experiments::flange_difference(cell.arm(), q_target, h.true_joints);
  EXPECT_LT(home.mm, 0.5);
  EXPECT_LT(home.deg, 0.1);
  EXPECT_EQ(cell.lost_frames(), 0);
}
