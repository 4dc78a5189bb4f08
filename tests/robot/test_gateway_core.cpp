// GatewayCore with a fake clock and an ideal controller: every safety link alone, the mode
// machine, jogging and move-to. Deterministic: no threads, no sockets, no wall-clock time.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gateway_fixture.hpp"
#include "vigor/geometry/se3.hpp"

namespace vigor::robot_gateway {
namespace {

using kinematics::deg;
using testing::camera_screw;
using testing::IdealController;
using testing::parameters_with;

struct Cell {
  explicit Cell(std::initializer_list<const char*> overrides = {},
                JointVector q0 = kinematics::rx90_ready_joints())
      : core(parameters_with(overrides), clock), controller(core, clock, q0) {
    controller.step();  // first State: the core knows the joints
  }
  FakeClock clock;
  GatewayCore core;
  IdealController controller;

  // Streams `screw` for `cycles` cycles, one screw every `every` cycles (the servo's rate).
  void stream(const ScrewInput& screw, int cycles, int every = 10) {
    for (int i = 0; i < cycles; ++i) {
      if (i % every == 0) core.submit_screw(screw);
      controller.step();
    }
  }
};

TEST(GatewayCore, DisarmedCommandsZeroWhateverArrives) {
  Cell cell;
  EXPECT_EQ(cell.core.status().mode, Mode::kDisarmed);
  const Outcome o = cell.core.submit_screw(camera_screw(0.05, 0, 0, 0, 0, 0.1));
  EXPECT_EQ(o.kind, Outcome::kIgnored);
  cell.stream(camera_screw(0.05, 0, 0, 0, 0, 0.1), 100);
  for (const auto& v : cell.controller.history) EXPECT_EQ(v, JointVector::Zero());
  EXPECT_EQ(cell.controller.q(), kinematics::rx90_ready_joints());
}

TEST(GatewayCore, ArmedScrewMovesTheCameraAsCommanded) {
  Cell cell;
  ASSERT_TRUE(cell.core.arm().accepted());
  cell.stream(camera_screw(0.0, 0.0, 0.02, 0, 0, 0), 200, 5);
  EXPECT_EQ(cell.core.status().mode, Mode::kArmed);
  EXPECT_GT(cell.controller.v().norm(), 0.0);
  // The camera moves along its own z axis: compare the camera pose before and after.
  const auto arm = kinematics::rx90_model();
  const auto mount = cell.core.parameters().calibrated_camera_from_flange();
  const Eigen::Isometry3d c0 =
      arm.base_from_flange(kinematics::rx90_ready_joints()) * mount.inverse();
  const Eigen::Isometry3d c1 = arm.base_from_flange(cell.controller.q()) * mount.inverse();
  const Eigen::Vector3d moved_in_camera = c0.inverse() * c1.translation();
  EXPECT_GT(moved_in_camera.z(), 0.01);
  EXPECT_LT(std::hypot(moved_in_camera.x(), moved_in_camera.y()),
            1e-3 * moved_in_camera.z() + 1e-5);
}

// The fixed-stereo cell's screw (screw.frame_id=base): [V_R Omega_R] of paper §3.2, through every
// guard. Once the acceleration limit let the arm reach the commanded speed, one 4 ms step must
// move the flange as exp(xi^ dt) T.
TEST(GatewayCore, BaseFrameScrewMovesTheFlangeAsItsExponential) {
  Cell cell({"screw.frame_id=base"});
  ASSERT_TRUE(cell.core.arm().accepted());
  ScrewInput screw;
  screw.frame_id = "base";
  screw.twist << 0.02, -0.01, 0.015, 0.05, -0.04, 0.08;
  cell.stream(screw, 150, 5);
  ASSERT_EQ(cell.core.status().mode, Mode::kArmed);
  const auto arm = kinematics::rx90_model();
  const Eigen::Isometry3d T0 = arm.base_from_flange(cell.controller.q());
  cell.core.submit_screw(screw);
  cell.controller.step();
  const Eigen::Isometry3d T1 = arm.base_from_flange(cell.controller.q());
  const double dt = IdealController::kDt;
  const Eigen::Isometry3d expected = geometry::se3_exp(screw.twist * dt) * T0;
  const double moved = (T1.matrix() - T0.matrix()).norm();
  ASSERT_GT(moved, 1e-4);
  // Euler integration of the joints over one cycle: second order in dt.
  EXPECT_LT((T1.matrix() - expected.matrix()).norm(), 0.01 * moved);
  // A camera-frame screw is now refused: the frame ids are not interchangeable.
  const Outcome o = cell.core.submit_screw(camera_screw(0.01, 0, 0, 0, 0, 0));
  EXPECT_EQ(o.kind, Outcome::kRefused);
}

TEST(GatewayCore, UnknownScrewFrameIsAConfigurationError) {
  EXPECT_THROW(parameters_with({"screw.frame_id=tool"}), runtime::ConfigError);
}

TEST(GatewayCore, NanScrewIsRefusedAndStopsAnArmedArm) {
  Cell cell;
  ASSERT_TRUE(cell.core.arm().accepted());
  cell.stream(camera_screw(0.02, 0, 0, 0, 0, 0), 100, 5);
  ASSERT_GT(cell.controller.v().norm(), 0.0);
  const Outcome o =
      cell.core.submit_screw(camera_screw(std::numeric_limits<double>::quiet_NaN(), 0, 0, 0, 0, 0));
  EXPECT_EQ(o.kind, Outcome::kRefused);
  EXPECT_NE(o.reason.find("NaN"), std::string::npos);
  EXPECT_EQ(cell.core.status().commands_refused, 1u);
  EXPECT_NE(cell.core.status().stop_reason.find("refused screw"), std::string::npos);
  cell.controller.run(200);
  EXPECT_EQ(cell.core.status().mode, Mode::kFault);
  EXPECT_EQ(cell.controller.v(), JointVector::Zero());
  for (const auto& v : cell.controller.history) EXPECT_TRUE(v.allFinite());
  // Infinite too, and refused even when disarmed (then nothing to stop).
  EXPECT_EQ(
      cell.core.submit_screw(camera_screw(0, 0, 0, 0, std::numeric_limits<double>::infinity(), 0))
          .kind,
      Outcome::kRefused);
}

TEST(GatewayCore, OtherFrameIdsAndAbsurdSpeedsAreRefused) {
  Cell cell;
  ASSERT_TRUE(cell.core.arm().accepted());
  ScrewInput base = camera_screw(0.01, 0, 0, 0, 0, 0);
  base.frame_id = "base";
  const Outcome o = cell.core.submit_screw(base);
  EXPECT_EQ(o.kind, Outcome::kRefused);
  EXPECT_NE(o.reason.find("'base' is not 'camera'"), std::string::npos);
  EXPECT_EQ(cell.core.status().mode, Mode::kStopping);

  Cell other;
  ASSERT_TRUE(other.core.arm().accepted());
  const Outcome fast = other.core.submit_screw(camera_screw(5.0, 0, 0, 0, 0, 0));
  EXPECT_EQ(fast.kind, Outcome::kRefused);
  EXPECT_NE(fast.reason.find("screw.refuse_linear"), std::string::npos);
}

TEST(GatewayCore, OverSpeedScrewIsSaturatedWithDirectionKept) {
  // Other guards off so that only the Cartesian saturation acts on the command.
  Cell cell({"guards.acceleration=false", "guards.singularity=false", "guards.joint_limits=false"});
  ASSERT_TRUE(cell.core.arm().accepted());
  const ScrewInput screw = camera_screw(0.6, 0.0, 0.3, 0.0, 0.4, 0.0);  // |v| = 0.67 > 0.25
  ASSERT_TRUE(cell.core.submit_screw(screw).accepted());
  const JointVector qdot = cell.controller.step();
  EXPECT_TRUE(cell.core.status().active_limits & limit::kVelocity);
  // The flange twist produced equals the requested one scaled by one factor.
  const ScrewMapper mapper(kinematics::rx90_model(), cell.core.parameters().calibrated_camera_from_flange(),
                           0.05, 0.05);
  const Twist produced =
      kinematics::rx90_model().jacobian_flange(kinematics::rx90_ready_joints()) * qdot;
  const Twist wanted = mapper.flange_twist_from_camera(screw.twist);
  EXPECT_NEAR(produced.normalized().dot(wanted.normalized()), 1.0, 1e-9);
  EXPECT_NEAR(produced.norm() / wanted.norm(), 0.25 / screw.twist.head<3>().norm(), 1e-9);
}

TEST(GatewayCore, DeadlineHoldsThenDeceleratesThenZero) {
  Cell cell({"guards.singularity=false", "guards.joint_limits=false"});
  ASSERT_TRUE(cell.core.arm().accepted());
  cell.stream(camera_screw(0.0, 0.2, 0.0, 0, 0, 0), 100, 1);
  const JointVector cruising = cell.controller.v();
  ASSERT_GT(cruising.norm(), 0.0);
  // The servo dies. The last screw is held for 96 ms (24 cycles): the command of the 25th cycle
  // acts at the controller's next cycle, 100 ms after the last screw, so it already decelerates.
  for (int i = 0; i < 24; ++i) {
    cell.controller.step();
    EXPECT_EQ(cell.core.status().mode, Mode::kArmed) << i;
  }
  EXPECT_LT((cell.controller.v() - cruising).norm(), 0.05 * cruising.norm());
  // Then a controlled stop: its first command takes effect when the deadline runs out.
  cell.controller.step();
  const auto s = cell.core.status();
  EXPECT_EQ(s.mode, Mode::kStopping);
  EXPECT_TRUE(s.active_limits & limit::kDeadline);
  EXPECT_NE(s.stop_reason.find("command deadline"), std::string::npos);
  EXPECT_LT(cell.controller.v().norm(), cruising.norm());
  // Decelerates along the path at <= limits.stop_deceleration (6 rad/s^2) to exactly zero.
  const JointVector onset = cell.controller.v();  // first command of the ramp
  JointVector previous = onset;
  int stop_cycles = 0;
  for (int i = 0; i < 200 && cell.core.status().mode == Mode::kStopping; ++i) {
    const JointVector v = cell.controller.step();
    ++stop_cycles;
    EXPECT_LE((previous - v).cwiseAbs().maxCoeff(), 10.0 * 0.004 + 1e-12);
    if (v.norm() > 0) {
      EXPECT_NEAR(v.normalized().dot(onset.normalized()), 1.0, 1e-9);  // along the path
    }
    previous = v;
  }
  EXPECT_GT(stop_cycles, 3);  // a ramp, not a jump to zero
  EXPECT_EQ(cell.core.status().mode, Mode::kFault);
  EXPECT_EQ(cell.controller.v(), JointVector::Zero());
  // Screws arriving again do not restart anything: the stop is latched.
  cell.stream(camera_screw(0.0, 0.03, 0.0, 0, 0, 0), 50, 5);
  EXPECT_EQ(cell.controller.v(), JointVector::Zero());
  EXPECT_EQ(cell.core.arm().kind, Outcome::kRefused);
}

TEST(GatewayCore, WithoutTheDeadlineGuardTheScrewIsHeld) {
  // The counter-test: proves the test above depends on the deadline code.
  Cell cell({"guards.deadline=false"});
  ASSERT_TRUE(cell.core.arm().accepted());
  cell.stream(camera_screw(0.0, 0.03, 0.0, 0, 0, 0), 50, 5);
  cell.controller.run(100);
  EXPECT_EQ(cell.core.status().mode, Mode::kArmed);
  EXPECT_GT(cell.controller.v().norm(), 0.0);
}

TEST(GatewayCore, JointLimitApproachedUnderAScrewHalts) {
  // Joint 1 near +160 deg; a screw that turns the arm about the base z axis (base twist w_z > 0
  // mapped into the camera frame) drives joint 1 into its limit.
  JointVector q0 = kinematics::rx90_ready_joints();
  q0[0] = deg(150);
  Cell cell({"guards.singularity=false", "screw.deadline_ms=10000"}, q0);
  const auto arm = kinematics::rx90_model();
  const auto mount = cell.core.parameters().calibrated_camera_from_flange();
  const Eigen::Isometry3d base_from_camera = arm.base_from_flange(q0) * mount.inverse();
  // A base twist of pure rotation about base z, as the camera's body twist.
  Twist base_twist;
  base_twist << 0, 0, 0, 0, 0, 0.3;
  const Eigen::Matrix3d R = base_from_camera.linear();
  const Eigen::Vector3d p = base_from_camera.translation();
  Twist body;
  body.tail<3>() = R.transpose() * base_twist.tail<3>();
  body.head<3>() = R.transpose() * (base_twist.head<3>() + base_twist.tail<3>().cross(p));
  ScrewInput screw;
  screw.frame_id = "camera";
  screw.twist = body;
  ASSERT_TRUE(cell.core.arm().accepted());
  bool limited = false;
  for (int i = 0; i < 3000; ++i) {
    if (i % 5 == 0) cell.core.submit_screw(screw);  // a servo streaming the same screw
    cell.controller.step();
    limited = limited || (cell.core.status().active_limits & limit::kJointPosition);
  }
  EXPECT_TRUE(limited);
  const double upper = kinematics::rx90_description().limits.upper[0];
  EXPECT_LE(cell.controller.q()[0], upper - 0.05 + 1e-9);
  EXPECT_GT(cell.controller.q()[0], upper - 0.06);
  EXPECT_EQ(cell.controller.v(), JointVector::Zero());
  EXPECT_EQ(cell.core.status().mode, Mode::kArmed);  // a halt, not a fault
}

TEST(GatewayCore, SingularityApproachedDeceleratesThenHalts) {
  // Wrist at q5 = -25 deg, a screw that straightens it (towards the q5 = 0 singularity).
  JointVector q0 = kinematics::rx90_ready_joints();
  q0[4] = deg(-25);
  Cell cell({"guards.joint_limits=false", "screw.deadline_ms=10000"}, q0);
  const auto arm = kinematics::rx90_model();
  const auto mount = cell.core.parameters().calibrated_camera_from_flange();
  // Camera twist that joint 5 alone would produce at q0 (body frame of the camera).
  const Twist flange_twist = arm.jacobian_flange(q0).col(4) * 0.3;
  const Twist camera_twist = geometry::adjoint(mount) * flange_twist;  // V_c = Ad(c<-f) V_f
  ScrewInput screw;
  screw.frame_id = "camera";
  screw.twist = camera_twist;
  ASSERT_TRUE(cell.core.arm().accepted());
  bool decelerating = false;
  double peak = 0;
  for (int i = 0; i < 5000; ++i) {
    if (i % 5 == 0) cell.core.submit_screw(screw);
    const JointVector v = cell.controller.step();
    peak = std::max(peak, v.norm());
    if (cell.core.status().active_limits & limit::kSingularity) decelerating = true;
  }
  EXPECT_TRUE(decelerating);
  EXPECT_EQ(cell.controller.v(), JointVector::Zero());
  const double k = kinematics::condition_number(arm.jacobian_flange(cell.controller.q()));
  EXPECT_LE(k, 30.0 + 0.5);
  EXPECT_GT(k, 17.0);
  EXPECT_LT(std::fabs(cell.controller.q()[4]), deg(25));
}

TEST(GatewayCore, ReconnectLeavesTheGatewayDisarmed) {
  Cell cell;
  ASSERT_TRUE(cell.core.arm().accepted());
  cell.stream(camera_screw(0.0, 0.02, 0.0, 0, 0, 0), 50, 5);
  cell.core.on_disconnected("test cut");
  EXPECT_EQ(cell.core.status().mode, Mode::kDisconnected);
  EXPECT_NE(cell.core.status().stop_reason.find("controller link lost: test cut"),
            std::string::npos);
  cell.core.on_connected(4'000'000);
  EXPECT_EQ(cell.core.status().mode, Mode::kFault);
  cell.stream(camera_screw(0.0, 0.02, 0.0, 0, 0, 0), 50, 5);
  EXPECT_EQ(cell.controller.v(), JointVector::Zero());
  EXPECT_EQ(cell.core.arm().kind, Outcome::kRefused);
  ASSERT_TRUE(cell.core.clear().accepted());
  EXPECT_EQ(cell.core.status().mode, Mode::kDisarmed);  // cleared, still not armed
  cell.stream(camera_screw(0.0, 0.02, 0.0, 0, 0, 0), 20, 5);
  EXPECT_EQ(cell.controller.v(), JointVector::Zero());
  EXPECT_TRUE(cell.core.arm().accepted());

  // A disarmed gateway that loses the link comes back disarmed, nothing latched.
  Cell idle;
  idle.core.on_disconnected("test cut");
  idle.core.on_connected(4'000'000);
  EXPECT_EQ(idle.core.status().mode, Mode::kDisarmed);
  EXPECT_TRUE(idle.core.status().stop_reason.empty());
}

TEST(GatewayCore, ControllerFaultLatchesAndClearReArmsTheController) {
  Cell cell;
  ASSERT_TRUE(cell.core.arm().accepted());
  cell.stream(camera_screw(0.0, 0.02, 0.0, 0, 0, 0), 50, 5);
  cell.controller.status = controller_link::ControllerStatus::kFaulted;
  cell.controller.faults = controller_link::fault::kWatchdog;
  cell.controller.step();
  auto s = cell.core.status();
  EXPECT_EQ(s.mode, Mode::kFault);
  EXPECT_NE(s.stop_reason.find("controller stopped: watchdog"), std::string::npos);
  cell.controller.run(10);
  EXPECT_EQ(cell.controller.last_flags & controller_link::command_flag::kRearm, 0u);  // not before clear
  ASSERT_TRUE(cell.core.clear().accepted());
  cell.controller.step();
  EXPECT_TRUE(cell.controller.last_flags & controller_link::command_flag::kRearm);
  EXPECT_EQ(cell.core.arm().kind, Outcome::kRefused);  // not while re-arming
  cell.controller.status = controller_link::ControllerStatus::kRunning;
  cell.controller.faults = 0;
  cell.controller.step();
  EXPECT_FALSE(cell.core.status().rearming_controller);
  EXPECT_EQ(cell.core.status().mode, Mode::kDisarmed);
  EXPECT_TRUE(cell.core.arm().accepted());
}

TEST(GatewayCore, OperatorStopIsLatchedUntilCleared) {
  Cell cell;
  ASSERT_TRUE(cell.core.arm().accepted());
  cell.stream(camera_screw(0.0, 0.02, 0.0, 0, 0, 0), 50, 5);
  cell.core.stop("panel button");
  EXPECT_EQ(cell.core.status().mode, Mode::kStopping);
  EXPECT_EQ(cell.core.clear().kind, Outcome::kRefused);  // still moving
  cell.stream(camera_screw(0.0, 0.02, 0.0, 0, 0, 0), 100, 5);
  EXPECT_EQ(cell.core.status().mode, Mode::kFault);
  EXPECT_EQ(cell.core.status().stop_reason, "operator stop: panel button");
  EXPECT_TRUE(cell.core.clear().accepted());
  EXPECT_TRUE(cell.core.status().stop_reason.empty());
}

TEST(GatewayCore, DisarmStopsWithoutLatching) {
  Cell cell;
  ASSERT_TRUE(cell.core.arm().accepted());
  cell.stream(camera_screw(0.0, 0.02, 0.0, 0, 0, 0), 50, 5);
  cell.core.disarm();
  cell.stream(camera_screw(0.0, 0.02, 0.0, 0, 0, 0), 100, 5);
  EXPECT_EQ(cell.core.status().mode, Mode::kDisarmed);
  EXPECT_TRUE(cell.core.status().stop_reason.empty());
  EXPECT_EQ(cell.controller.v(), JointVector::Zero());
}

TEST(GatewayCore, JointJogIsSlowAndStopsWhenJogCommandsStop) {
  Cell cell;
  JointVector jog = JointVector::Zero();
  jog[1] = 1.0;  // asks for 1 rad/s, jog limit is 0.2
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(cell.core.jog_joints(jog).accepted());  // the operator holds the jog key
    cell.controller.step();
  }
  EXPECT_EQ(cell.core.status().mode, Mode::kJogging);
  EXPECT_NEAR(cell.controller.v()[1], 0.2, 1e-9);
  // Released: the deadman (250 ms = 62.5 cycles) expires, then the ramp brings the arm to rest.
  cell.controller.run(62);
  EXPECT_EQ(cell.core.status().mode, Mode::kJogging);
  cell.controller.run(2);
  EXPECT_EQ(cell.core.status().mode, Mode::kStopping);
  cell.controller.run(20);
  EXPECT_EQ(cell.core.status().mode, Mode::kDisarmed);
  EXPECT_EQ(cell.controller.v(), JointVector::Zero());
  EXPECT_TRUE(cell.core.status().stop_reason.empty());
}

TEST(GatewayCore, CartesianJogMovesTheFlangeInTheBaseFrame) {
  Cell cell;
  Twist t = Twist::Zero();
  t[2] = 0.5;  // up, saturated to 0.05 m/s
  const auto arm = kinematics::rx90_model();
  const Eigen::Vector3d p0 = arm.base_from_flange(cell.controller.q()).translation();
  for (int i = 0; i < 250; ++i) {
    if (i % 10 == 0) {
      ASSERT_TRUE(cell.core.jog_cartesian(t).accepted());
    }
    cell.controller.step();
  }
  const Eigen::Vector3d d = arm.base_from_flange(cell.controller.q()).translation() - p0;
  EXPECT_GT(d.z(), 0.03);
  EXPECT_LT(d.z(), 0.05 * 1.0 + 1e-3);  // 1 s at <= 0.05 m/s
  EXPECT_LT(d.head<2>().norm(), 1e-3);
}

TEST(GatewayCore, MoveToFollowsATrapezoidAndArrives) {
  Cell cell;
  JointVector goal = kinematics::rx90_ready_joints();
  goal[0] += 0.3;
  goal[4] -= 0.2;
  ASSERT_TRUE(cell.core.move_to(goal).accepted());
  EXPECT_EQ(cell.core.arm().kind, Outcome::kRefused);  // one motion at a time
  double peak = 0;
  int cycles = 0;
  while (cell.core.status().mode == Mode::kMoving && cycles < 5000) {
    peak = std::max(peak, cell.controller.step().cwiseAbs().maxCoeff());
    ++cycles;
  }
  EXPECT_EQ(cell.core.status().mode, Mode::kDisarmed);
  EXPECT_LE((cell.controller.q() - goal).cwiseAbs().maxCoeff(), 2e-4);
  // Joint 1 travels most: its peak is the move speed (0.3 x 0.5 x 356 deg/s) at most.
  EXPECT_LE(peak, 0.3 * 0.5 * deg(356) + 1e-6);
  // And back where it started (`vigor op` keeps named positions; the gateway gets joints).
  ASSERT_TRUE(cell.core.move_to(kinematics::rx90_ready_joints()).accepted());
  cell.controller.run(3000);
  EXPECT_LE((cell.controller.q() - kinematics::rx90_ready_joints()).cwiseAbs().maxCoeff(), 2e-4);
  JointVector beyond = goal;
  beyond[2] = deg(143);
  EXPECT_EQ(cell.core.move_to(beyond).kind, Outcome::kRefused);
}

TEST(GatewayCore, EveryCommandEchoesItsState) {
  Cell cell;
  ASSERT_TRUE(cell.core.arm().accepted());
  cell.stream(camera_screw(0.01, 0, 0, 0, 0, 0), 20, 1);  // IdealController checks the echo
  EXPECT_EQ(cell.controller.history.size(), 21u);
}

}  // namespace
}  // namespace vigor::robot_gateway
