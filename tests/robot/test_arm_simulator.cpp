// The controller's arm model cycle by cycle: limits, the watchdog stop and the re-arm rule.
#include <gtest/gtest.h>

#include "vigor/kinematics/rx90.hpp"
#include "vigor/robot_sim/arm_simulator.hpp"

namespace vigor::robot_sim {
namespace {

using kinematics::JointVector;
using controller_link::ControllerStatus;

constexpr double kDt = 0.004;

ArmSimulatorConfig config() {
  ArmSimulatorConfig c;
  c.limits = kinematics::rx90_description().limits;
  c.acceleration = JointVector::Constant(10.0);
  c.deceleration = JointVector::Constant(5.0);
  c.watchdog_missed_cycles = 5;
  c.rearm_fresh_cycles = 5;
  return c;
}

JointVector joint1(double v) {
  JointVector q = JointVector::Zero();
  q[0] = v;
  return q;
}

CycleInput command(const JointVector& v, uint64_t echo = 1) {
  CycleInput in;
  in.command_on_time = true;
  in.apply_velocity = v;
  in.apply_echo = echo;
  return in;
}

// Runs `cycles` cycles each answered with velocity v.
void drive(ArmSimulator& sim, const JointVector& v, int cycles) {
  for (int i = 0; i < cycles; ++i) sim.step(kDt, command(v));
}

TEST(ArmSimulator, WaitsThenFollowsCommandsWithinTheAccelerationLimit) {
  ArmSimulator sim(config(), kinematics::rx90_ready_joints());
  sim.step(kDt, CycleInput{});
  EXPECT_EQ(sim.status(), ControllerStatus::kWaiting);
  sim.step(kDt, command(joint1(0.2)));
  EXPECT_EQ(sim.status(), ControllerStatus::kRunning);
  EXPECT_NEAR(sim.velocity()[0], 10.0 * kDt, 1e-12);  // acceleration-limited first step
  EXPECT_TRUE(sim.faults() & controller_link::fault::kAccelClamped);
  drive(sim, joint1(0.2), 100);
  EXPECT_NEAR(sim.velocity()[0], 0.2, 1e-12);
  EXPECT_FALSE(sim.faults() & controller_link::fault::kAccelClamped);
  // Ramp of 5 cycles (0.02 s) then 96 cycles at 0.2 rad/s.
  const double expected = 0.04 * kDt * (1 + 2 + 3 + 4 + 5) + 0.2 * kDt * 96;
  EXPECT_NEAR(sim.position()[0] - kinematics::rx90_ready_joints()[0], expected, 1e-9);
}

TEST(ArmSimulator, ClampsSpeedKeepingDirection) {
  auto c = config();
  c.acceleration = JointVector::Constant(1e6);  // speed limit alone
  ArmSimulator sim(c, kinematics::rx90_ready_joints());
  JointVector v = JointVector::Zero();
  v[0] = 20.0;  // far over 356 deg/s
  v[1] = 10.0;
  drive(sim, v, 3);
  EXPECT_TRUE(sim.faults() & controller_link::fault::kSpeedClamped);
  EXPECT_NEAR(sim.velocity()[0], c.limits.max_speed[0], 1e-9);
  EXPECT_NEAR(sim.velocity()[1] / sim.velocity()[0], 0.5, 1e-12);
}

TEST(ArmSimulator, HoldsAJointAtItsPositionLimit) {
  JointVector q0 = kinematics::rx90_ready_joints();
  q0[0] = kinematics::deg(159.9);
  ArmSimulator sim(config(), q0);
  drive(sim, joint1(1.0), 200);
  EXPECT_DOUBLE_EQ(sim.position()[0], kinematics::deg(160));
  EXPECT_EQ(sim.velocity()[0], 0.0);
  EXPECT_TRUE(sim.faults() & controller_link::fault::kJointLimit);
  drive(sim, joint1(-0.5), 100);  // away from the limit is allowed
  EXPECT_LT(sim.position()[0], kinematics::deg(160));
}

TEST(ArmSimulator, HoldsTheCommandThroughFewerThanNMissedCycles) {
  ArmSimulator sim(config(), kinematics::rx90_ready_joints());
  drive(sim, joint1(0.2), 50);
  for (int i = 0; i < 4; ++i) sim.step(kDt, CycleInput{});
  EXPECT_EQ(sim.status(), ControllerStatus::kRunning);
  EXPECT_NEAR(sim.velocity()[0], 0.2, 1e-12);
  drive(sim, joint1(0.2), 1);  // the counter restarts
  for (int i = 0; i < 4; ++i) sim.step(kDt, CycleInput{});
  EXPECT_EQ(sim.status(), ControllerStatus::kRunning);
}

TEST(ArmSimulator, StopsByItselfAfterNMissedCyclesAtTheStopDeceleration) {
  ArmSimulator sim(config(), kinematics::rx90_ready_joints());
  JointVector v = joint1(1.0);
  v[2] = -0.5;
  drive(sim, v, 200);
  for (int i = 0; i < 4; ++i) sim.step(kDt, CycleInput{});
  EXPECT_EQ(sim.status(), ControllerStatus::kRunning);
  sim.step(kDt, CycleInput{});  // the fifth missed cycle
  EXPECT_EQ(sim.status(), ControllerStatus::kStopping);
  EXPECT_TRUE(sim.faults() & controller_link::fault::kWatchdog);
  EXPECT_LT(sim.velocity()[0], 1.0);  // deceleration starts in the cycle the watchdog fires
  int cycles = 1;
  JointVector previous = sim.velocity();
  while (sim.status() == ControllerStatus::kStopping && cycles < 10000) {
    sim.step(kDt, command(v));  // commands are ignored while stopping
    EXPECT_LE((previous - sim.velocity()).cwiseAbs().maxCoeff(), 5.0 * kDt + 1e-9);
    EXPECT_NEAR(sim.velocity()[2] / std::max(sim.velocity()[0], 1e-300), -0.5,
                sim.velocity()[0] > 0 ? 1e-9 : 1.0);  // along the path
    previous = sim.velocity();
    ++cycles;
  }
  EXPECT_EQ(sim.status(), ControllerStatus::kFaulted);
  EXPECT_EQ(sim.velocity(), JointVector::Zero());
  EXPECT_EQ(cycles, 50);  // 1 rad/s at 5 rad/s^2: 0.2 s = 50 cycles
}

TEST(ArmSimulator, RearmNeedsAFreshStreamOfZeroCommands) {
  ArmSimulator sim(config(), kinematics::rx90_ready_joints());
  drive(sim, joint1(0.1), 50);
  for (int i = 0; i < 5; ++i) sim.step(kDt, CycleInput{});
  while (sim.status() == ControllerStatus::kStopping) sim.step(kDt, CycleInput{});
  ASSERT_EQ(sim.status(), ControllerStatus::kFaulted);

  // A stream resumes: moving commands are ignored, the arm stays at rest.
  const JointVector parked = sim.position();
  drive(sim, joint1(0.3), 20);
  EXPECT_EQ(sim.status(), ControllerStatus::kFaulted);
  EXPECT_EQ(sim.position(), parked);

  // Re-arm too early (stream not yet fresh after a gap) is refused.
  sim.step(kDt, CycleInput{});
  CycleInput rearm = command(JointVector::Zero());
  rearm.rearm_request = true;
  for (int i = 0; i < 4; ++i) sim.step(kDt, rearm);
  EXPECT_EQ(sim.status(), ControllerStatus::kFaulted);
  sim.step(kDt, rearm);  // fifth consecutive on-time command
  EXPECT_EQ(sim.status(), ControllerStatus::kRunning);
  EXPECT_EQ(sim.faults() & controller_link::fault::kWatchdog, 0u);
  drive(sim, joint1(0.1), 10);
  EXPECT_GT(sim.position()[0], parked[0]);
}

TEST(ArmSimulator, LosingTheClientStopsAtOnce) {
  ArmSimulator sim(config(), kinematics::rx90_ready_joints());
  drive(sim, joint1(0.5), 100);
  CycleInput lost;
  lost.client_lost = true;
  lost.protocol_error = true;
  sim.step(kDt, lost);
  EXPECT_EQ(sim.status(), ControllerStatus::kStopping);
  EXPECT_TRUE(sim.faults() & controller_link::fault::kClientLost);
  EXPECT_TRUE(sim.faults() & controller_link::fault::kProtocolError);
}

TEST(ArmSimulator, AnIdleStreamThatEndsIsNotAFault) {
  ArmSimulator sim(config(), kinematics::rx90_ready_joints());
  drive(sim, JointVector::Zero(), 20);
  ASSERT_EQ(sim.status(), ControllerStatus::kRunning);
  for (int i = 0; i < 5; ++i) sim.step(kDt, CycleInput{});
  EXPECT_EQ(sim.status(), ControllerStatus::kWaiting);
  EXPECT_EQ(sim.faults(), 0u);
  drive(sim, joint1(0.1), 10);  // a new stream starts as after power-up
  EXPECT_EQ(sim.status(), ControllerStatus::kRunning);
  EXPECT_GT(sim.velocity()[0], 0.0);
  // Still moving, however slowly: a real stop, latched.
  CycleInput lost;
  lost.client_lost = true;
  sim.step(kDt, lost);
  EXPECT_EQ(sim.status(), ControllerStatus::kStopping);
}

TEST(ArmSimulator, EncoderNoiseHasTheConfiguredSpread) {
  auto c = config();
  c.encoder_noise = 1e-4;
  ArmSimulator sim(c, JointVector::Zero());
  double sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) sum2 += sim.measured_position().squaredNorm();
  EXPECT_NEAR(std::sqrt(sum2 / (6.0 * n)), 1e-4, 3e-6);
  EXPECT_EQ(sim.position(), JointVector::Zero());  // the true position is not disturbed
}

}  // namespace
}  // namespace vigor::robot_sim
