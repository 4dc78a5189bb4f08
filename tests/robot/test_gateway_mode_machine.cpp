// The gateway's mode machine alone: transitions, the latched stop reason, and what it does with
// the motion sources' events (GatewayCore's tests cover the same rules through the core).
#include <gtest/gtest.h>

#include "vigor/robot_gateway/mode_machine.hpp"
#include "vigor/robot_gateway/motion_guards.hpp"

namespace vigor::robot_gateway {
namespace {

using controller_link::ControllerStatus;
using std::chrono::seconds;

struct Machine {
  Machine() {
    m.on_connected();
    (void)m.on_controller_state(ControllerStatus::kRunning, 0, now);
  }
  ModeMachine m;
  Nanoseconds now{seconds(1)};
};

TEST(ModeMachine, ConnectsDisarmedAndNeedsAStateBeforeAnyMotion) {
  ModeMachine m;
  EXPECT_EQ(m.mode(), Mode::kDisconnected);
  EXPECT_EQ(m.refusal(Mode::kArmed), "the controller is not connected");
  m.on_connected();
  EXPECT_EQ(m.mode(), Mode::kDisarmed);
  EXPECT_EQ(m.source(), Source::kNone);
  EXPECT_EQ(m.refusal(Mode::kArmed), "no controller State yet");
  (void)m.on_controller_state(ControllerStatus::kWaiting, 0, Nanoseconds(0));
  EXPECT_EQ(m.refusal(Mode::kArmed), "");
  EXPECT_TRUE(m.start(Mode::kArmed));
  EXPECT_EQ(m.source(), Source::kScrew);
  EXPECT_EQ(m.refusal(Mode::kArmed), "");  // arming an armed gateway: already done
  EXPECT_FALSE(m.start(Mode::kArmed));
  EXPECT_EQ(m.refusal(Mode::kJogging), "cannot jog while ARMED");
  EXPECT_EQ(m.refusal(Mode::kMoving), "cannot move while ARMED");
}

TEST(ModeMachine, ALatchedStopRampsOnceKeepsTheFirstReasonAndEndsInFault) {
  Machine x;
  ASSERT_TRUE(x.m.start(Mode::kArmed));
  EXPECT_TRUE(x.m.latch("first").start_ramp);
  EXPECT_EQ(x.m.mode(), Mode::kStopping);
  EXPECT_EQ(x.m.source(), Source::kStopRamp);
  EXPECT_FALSE(x.m.latch("second").start_ramp);  // already ramping down
  EXPECT_EQ(x.m.stop_reason(), "first");
  EXPECT_EQ(x.m.clear(true, x.now).kind, Outcome::kRefused);  // still stopping
  (void)x.m.on_event({MotionEvent::kAtRest, ""});
  EXPECT_EQ(x.m.mode(), Mode::kFault);
  EXPECT_EQ(x.m.refusal(Mode::kArmed), "a stop is latched (clear it first): first");
  EXPECT_EQ(x.m.clear(false, x.now).kind, Outcome::kRefused);  // the arm still moves
  EXPECT_TRUE(x.m.clear(true, x.now).accepted());
  EXPECT_EQ(x.m.mode(), Mode::kDisarmed);
  EXPECT_TRUE(x.m.stop_reason().empty());
}

TEST(ModeMachine, ALatchWhileIdleFaultsWithoutARamp) {
  Machine x;
  EXPECT_FALSE(x.m.latch("operator stop").start_ramp);
  EXPECT_EQ(x.m.mode(), Mode::kFault);
}

TEST(ModeMachine, ActsOnTheSourcesEvents) {
  Machine deadline;
  ASSERT_TRUE(deadline.m.start(Mode::kArmed));
  EXPECT_TRUE(
      deadline.m.on_event({MotionEvent::kDeadlineMissed, "command deadline: x"}).start_ramp);
  EXPECT_EQ(deadline.m.stop_reason(), "command deadline: x");
  EXPECT_EQ(deadline.m.stop_limit_bits(), limit::kDeadline);

  Machine jog;
  ASSERT_TRUE(jog.m.start(Mode::kJogging));
  EXPECT_EQ(jog.m.refusal(Mode::kJogging), "");  // a repeated jog holds the deadman
  EXPECT_TRUE(jog.m.on_event({MotionEvent::kDeadmanReleased, ""}).start_ramp);
  (void)jog.m.on_event({MotionEvent::kAtRest, ""});
  EXPECT_EQ(jog.m.mode(), Mode::kDisarmed);
  EXPECT_TRUE(jog.m.stop_reason().empty());

  Machine move;
  ASSERT_TRUE(move.m.start(Mode::kMoving));
  const Transition arrived = move.m.on_event({MotionEvent::kArrived, ""});
  EXPECT_FALSE(arrived.start_ramp);
  EXPECT_EQ(move.m.mode(), Mode::kDisarmed);
  ASSERT_TRUE(move.m.start(Mode::kMoving));
  EXPECT_TRUE(move.m.on_event({MotionEvent::kNotArrived, "move-to did not arrive"}).start_ramp);
  EXPECT_EQ(move.m.stop_reason(), "move-to did not arrive");

  Machine idle;  // an event of a source that no longer drives changes nothing
  (void)idle.m.on_event({MotionEvent::kAtRest, ""});
  EXPECT_EQ(idle.m.mode(), Mode::kDisarmed);
}

TEST(ModeMachine, TheLinkLostWhileMovingLatchesAndVoidsTheCommand) {
  Machine x;
  ASSERT_TRUE(x.m.start(Mode::kArmed));
  EXPECT_TRUE(x.m.on_disconnected("cut").command_void);
  EXPECT_EQ(x.m.mode(), Mode::kDisconnected);
  EXPECT_EQ(x.m.stop_reason(), "controller link lost: cut");
  x.m.on_connected();
  EXPECT_EQ(x.m.mode(), Mode::kFault);
  EXPECT_TRUE(x.m.on_disconnected("again").command_void);
  EXPECT_EQ(x.m.stop_reason(), "controller link lost: cut");  // the first reason stays
  EXPECT_FALSE(x.m.on_disconnected("again").command_void);    // lost once per connection
}

TEST(ModeMachine, AStoppedControllerIsReArmedAfterTheClear) {
  Machine x;
  ASSERT_TRUE(x.m.start(Mode::kArmed));
  const Transition t =
      x.m.on_controller_state(ControllerStatus::kFaulted, controller_link::fault::kWatchdog, x.now);
  EXPECT_TRUE(t.command_void);
  EXPECT_FALSE(t.start_ramp);  // the controller ramps the arm down itself
  EXPECT_EQ(x.m.mode(), Mode::kFault);
  ASSERT_TRUE(x.m.clear(true, x.now).accepted());
  EXPECT_TRUE(x.m.rearming());
  EXPECT_EQ(x.m.refusal(Mode::kArmed), "the controller is being re-armed");
  (void)x.m.on_controller_state(ControllerStatus::kFaulted, controller_link::fault::kWatchdog,
                                x.now + seconds(1));
  EXPECT_TRUE(x.m.stop_reason().empty());  // re-arming: no new latch
  (void)x.m.on_controller_state(ControllerStatus::kRunning, 0, x.now + seconds(1));
  EXPECT_FALSE(x.m.rearming());
  EXPECT_EQ(x.m.refusal(Mode::kArmed), "");

  Machine late;
  (void)late.m.on_controller_state(ControllerStatus::kFaulted, 0, late.now);
  ASSERT_TRUE(late.m.clear(true, late.now).accepted());
  (void)late.m.on_controller_state(ControllerStatus::kFaulted, 0, late.now + seconds(3));
  EXPECT_FALSE(late.m.rearming());
  EXPECT_EQ(late.m.mode(), Mode::kFault);
  EXPECT_NE(late.m.stop_reason().find("did not re-arm within 2 s"), std::string::npos);
}

TEST(ModeMachine, ModesAreNamedAsRobotStatusNamesThem) {
  EXPECT_EQ(to_string(Mode::kDisconnected), "DISCONNECTED");
  EXPECT_EQ(to_string(Mode::kDisarmed), "DISARMED");
  EXPECT_EQ(to_string(Mode::kFault), "FAULT");
}

}  // namespace
}  // namespace vigor::robot_gateway
