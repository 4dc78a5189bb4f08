// vigor_cell: the cell's world model composes the chain camera <- flange <- base <- turntable <-
// part, a missing turntable ignores its angle, the drive honours its speed, and two processes'
// parameters are compared key by key.

#include <gtest/gtest.h>

#include <cmath>

#include "vigor/cell/cell_model_parameters.hpp"
#include "vigor/cell/turntable_drive.hpp"
#include "vigor/geometry/se3.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/test/test_env.hpp"

namespace vigor::cell {
namespace {

CellModelParameters defaults() {
  CellModelParameters c;
  runtime::Parameters p("test");
  c.declare(p);
  return c;
}

TEST(CellModel, CameraFromPartIsTheChainOfTheCell) {
  CellModelParameters c = defaults();
  c.turntable_present = true;
  c.camera_from_flange_rotation = {0.1, -0.2, 0.05};
  const CellModel m = c.model();
  const auto arm = kinematics::rx90_model();
  const kinematics::JointVector q = kinematics::rx90_ready_joints();
  const double a = 0.3;
  const Eigen::Isometry3d expected =
      m.camera_from_flange * arm.base_from_flange(q).inverse() * m.turntable.base_from_turntable *
      Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) * m.turntable_from_part;
  EXPECT_TRUE(m.camera_from_part(arm, q, a).isApprox(expected, 1e-12));
  EXPECT_TRUE(
      (m.base_from_camera(arm, q) * m.camera_from_flange).isApprox(arm.base_from_flange(q), 1e-12));
}

TEST(CellModel, WithoutATurntableTheAngleChangesNothing) {
  const CellModel m = defaults().model();
  ASSERT_FALSE(m.turntable.present);
  EXPECT_TRUE(m.base_from_part(0.7).isApprox(m.base_from_part(0.0), 1e-15));
  EXPECT_TRUE(m.base_from_part(0.0).isApprox(
      m.turntable.base_from_turntable * m.turntable_from_part, 1e-15));
}

TEST(CellModel, DefaultPutsThePartUnderTheCameraAtTheReadyPose) {
  // The default world is the demo's: the part's origin on the optical axis, in front of it.
  const CellModel m = defaults().model();
  const auto arm = kinematics::rx90_model();
  const Eigen::Vector3d p =
      m.camera_from_part(arm, kinematics::rx90_ready_joints(), 0).translation();
  EXPECT_NEAR(p.x(), 0, 2e-3);
  EXPECT_NEAR(p.y(), 0, 2e-3);
  EXPECT_GT(p.z(), 0.2);
}

TEST(TurntableDrive, TurnsAtItsSpeedThenHolds) {
  TurntableModel table;
  table.present = true;
  table.initial_angle = 0.1;
  table.speed = 0.5;
  TurntableDrive drive(table);
  EXPECT_DOUBLE_EQ(drive.angle(), 0.1);
  drive.request(0.4);
  drive.step(0.2);
  EXPECT_NEAR(drive.angle(), 0.2, 1e-15);
  drive.step(1.0);
  EXPECT_DOUBLE_EQ(drive.angle(), 0.4);
  table.speed = 0;
  TurntableDrive stepper(table);
  stepper.request(-1.0);
  stepper.step(1e-3);
  EXPECT_DOUBLE_EQ(stepper.angle(), -1.0);
}

TEST(CellModelParameters, FirstDifferenceNamesTheKey) {
  CellModelParameters a = defaults(), b = defaults();
  EXPECT_EQ(first_difference(a, b), "");
  b.turntable_speed = 0.1;
  EXPECT_EQ(first_difference(a, b), "cell.turntable.speed");
  b = a;
  b.camera_from_flange_rotation[2] = 0.01;
  EXPECT_EQ(first_difference(a, b), "cell.camera_from_flange.rotation");
}

TEST(CellModelParameters, RefusesOutOfRangeValuesNamingTheKey) {
  CellModelParameters c;
  runtime::Parameters p("test");
  c.declare(p);
  try {
    p.load_string("cell:\n  turntable:\n    speed: -1\n", "world.yaml");
    FAIL() << "a negative speed was accepted";
  } catch (const runtime::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cell.turntable.speed"), std::string::npos) << what;
    EXPECT_NE(what.find("world.yaml"), std::string::npos) << what;
  }
}

TEST(CellModelParameters, TheShippedWorldFileIsTheDefaults) {
  // deploy/config/eye-in-hand-cell.yaml documents the defaults: reading it changes nothing.
  CellModelParameters from_file;
  runtime::Parameters p("test");
  from_file.declare(p);
  p.load_file(test::source_dir() + "/deploy/config/eye-in-hand-cell.yaml");
  EXPECT_EQ(first_difference(from_file, defaults()), "");
}

}  // namespace
}  // namespace vigor::cell
