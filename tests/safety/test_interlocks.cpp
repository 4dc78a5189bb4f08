// The gateway's arm interlocks (arm.interlocks): another component's heartbeat stat must be 1
// for ARM to be accepted, and a stop is latched when it falls, or the heartbeat stops, while
// armed — the fixed-stereo cell's goal_transfer.goal_ready (a reachable goal, the workpiece
// still where it was). The "component" is this test's own HealthReporter named goal_transfer;
// screws keep coming throughout, so nothing but the interlock can stop the arm.
#include <gtest/gtest.h>

#include "vigor/runtime/health.hpp"
#include "vigor/test/robot_cell.hpp"

namespace vigor::safety {
using namespace std::chrono_literals;
namespace {

const test::CellOptions kInterlocked{
    {}, {"arm.interlocks=goal_transfer.goal_ready", "arm.interlock_max_age_ms=1500"}, "", false};

void say(runtime::HealthReporter& h, double ready, const std::string& message) {
  h.set_stat("goal_ready", ready);
  h.set(ready == 1 ? msg::HEALTH_OK : msg::HEALTH_WARNING, message);
  h.beat();
}

TEST(Interlocks, ArmIsRefusedUntilTheInterlockHoldsAndAStopIsLatchedWhenItFalls) {
  test::RobotCell cell(kInterlocked);
  test::Repeating stream(20ms, [&] { cell.publish_screw({0, 0.02, 0, 0, 0, 0}); });
  // No heartbeat from goal_transfer at all: silence is not consent.
  cell.command(msg::OP_ARM, "robot_gateway");
  std::this_thread::sleep_for(800ms);
  EXPECT_EQ(cell.mode(), msg::ROBOT_DISARMED) << cell.logs();

  runtime::HealthReporter goal_transfer(cell.participant(), "goal_transfer");
  say(goal_transfer, 0, "no goal yet");
  std::this_thread::sleep_for(500ms);
  cell.command(msg::OP_ARM, "robot_gateway");
  std::this_thread::sleep_for(800ms);
  EXPECT_EQ(cell.mode(), msg::ROBOT_DISARMED) << "armed without a goal\n" << cell.logs();

  say(goal_transfer, 1, "goal ready");
  std::this_thread::sleep_for(500ms);
  cell.arm();
  ASSERT_TRUE(test::eventually([&] { return cell.joint_speed() > 0.005; }, 3s)) << cell.logs();

  say(goal_transfer, 0, "the workpiece moved");
  ASSERT_TRUE(test::eventually([&] { return cell.mode() == msg::ROBOT_FAULT; }, 2s)) << cell.logs();
  EXPECT_NE(cell.stop_reason().find("interlock goal_transfer.goal_ready does not hold (the "
                                    "workpiece moved)"),
            std::string::npos)
      << cell.stop_reason();
  EXPECT_TRUE(test::eventually([&] { return cell.joint_speed() < 1e-6; }, 3s))
      << "screws keep coming, the arm must not follow them";
  stream.stop();
}

TEST(Interlocks, AHeartbeatThatStopsWhileArmedLatchesAStop) {
  test::RobotCell cell(kInterlocked);
  test::Repeating stream(20ms, [&] { cell.publish_screw({0, 0.02, 0, 0, 0, 0}); });
  {
    runtime::HealthReporter goal_transfer(cell.participant(), "goal_transfer");
    say(goal_transfer, 1, "goal ready");
    std::this_thread::sleep_for(500ms);
    cell.arm();
    // The reporter beats no more (as a hung goal_transfer would).
    const auto armed_at = std::chrono::steady_clock::now();
    ASSERT_TRUE(test::eventually([&] { return cell.mode() == msg::ROBOT_FAULT; }, 4s))
        << cell.logs();
    EXPECT_GE(std::chrono::steady_clock::now() - armed_at, 800ms)
        << "stopped before the heartbeat was too old";
  }
  EXPECT_NE(cell.stop_reason().find("no heartbeat for"), std::string::npos) << cell.stop_reason();
  stream.stop();
}

}  // namespace
}  // namespace vigor::safety
