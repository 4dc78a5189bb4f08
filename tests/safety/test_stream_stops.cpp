// The two ways the command stream to a moving arm can end, each safety link tested with the
// others out of the way, every part in its own process and every time read off robot_sim's own
// cycle log:
//  - the servo process is killed mid-motion: the gateway's command deadline must begin the stop
//    within deadline + one cycle (+ slack) and bring the arm to rest within its deceleration.
//    robot_sim's watchdog cannot hide a missing deadline: the gateway keeps answering every
//    cycle, so the watchdog never fires (checked).
//  - the controller link is cut silently (a relay stops forwarding, no reset): robot_sim's
//    watchdog must stop the arm by itself, the gateway must publish the fault, and nothing may
//    move once the link is back until the operator clears and re-arms, although screws keep
//    coming the whole time (so the gateway's deadline never fires: it cannot hide the
//    watchdog).
#include <gtest/gtest.h>

#include "vigor/msg_convert/convert.hpp"
#include "vigor/test/robot_cell.hpp"

namespace vigor::safety {
using namespace std::chrono_literals;
using test::CellOptions;
using RobotCell = test::RobotCell;
namespace {

constexpr double kCycleMs = 4.0;
constexpr double kDeadlineMs = 100.0;
// Scheduling slack on a loaded 2-core host: DDS delivery of the last screw, the gateway's
// thread wake-up, one late controller cycle.
constexpr double kSlackMs = 30.0;
// From the last screw the gateway itself received, only its own reaction remains: robot_sim and
// the gateway's link thread run SCHED_FIFO (stop_latency: at most 103.8 ms over 52 runs under
// load, against 100 + 4).
constexpr double kGatewaySlackMs = 6.0;

Eigen::Isometry3d pose(double x, double y, double z) {
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  e.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  e.translation() = Eigen::Vector3d(x, y, z);
  return e;
}

msg::TrackedPose tracked(const Eigen::Isometry3d& e, uint64_t seq, msg::TrackingStatus status) {
  msg::TrackedPose m;
  m.header().stamp_ns(runtime::now_ns());
  m.header().frame_id("camera");
  m.header().seq(seq);
  m.image_seq(seq);
  m.child_frame_id("ship_part");
  msg_convert::set_pose(m, e);
  m.status(status);
  m.quality(status == msg::TRACKING_OK ? 0.9 : 0.0);
  if (status != msg::TRACKING_OK) m.reason("test: lost");
  return m;
}

TEST(StreamStops, KilledServoStopsTheArmWithinTheDeadlineAndTheDeceleration) {
  RobotCell cell({{}, {"screw.deadline_ms=" + std::to_string(kDeadlineMs)}, "", false});
  // The real servo, taught at one pose and then shown another 3 cm away: it streams the
  // clamped screw (and repeats it at 50 Hz) while the test keeps the pose fresh.
  cell.start_servo({"max_linear_m_s=0.05", "max_angular_rad_s=0.15", "pose_timeout_ms=10000"});
  std::atomic<uint64_t> seq{0};
  ASSERT_TRUE(test::eventually([&] { return cell.pose_publisher().matched() > 0; }, 10s))
      << cell.logs();
  // pose_servo teaches from the mean of a window of poses and needs >= 10 of them.
  for (int i = 0; i < 20; ++i) {
    cell.pose_publisher().publish(tracked(pose(0, 0, 0.35), ++seq, msg::TRACKING_OK));
    std::this_thread::sleep_for(40ms);
  }
  cell.command(msg::OP_TEACH, "pose_servo");
  ASSERT_TRUE(test::eventually(
      [&] { return cell.servo().find(std::regex("(target taught)"), 1).has_value(); }, 5s))
      << cell.logs();
  test::Repeating poses(40ms, [&] {
    cell.pose_publisher().publish(tracked(pose(0.03, 0, 0.35), ++seq, msg::TRACKING_OK));
  });
  cell.arm();
  std::this_thread::sleep_for(1500ms);  // up to the servo's speed limit
  const int64_t kill_ns = runtime::monotonic_ns();
  cell.servo().process().send_signal(SIGKILL);
  // The pose stream goes on: only the servo's death may stop the arm.
  ASSERT_TRUE(test::eventually([&] { return cell.mode() == msg::ROBOT_FAULT; }, 3s)) << cell.logs();
  EXPECT_NE(cell.stop_reason().find("command deadline"), std::string::npos) << cell.stop_reason();
  std::this_thread::sleep_for(1100ms);  // a Health after the kill carries the last screw's time
  poses.stop();
  const auto gateway_rx_ns = cell.health_stat("robot_gateway", "last_screw_rx_ns");
  ASSERT_TRUE(gateway_rx_ns) << "the gateway's Health has no last_screw_rx_ns";
  // The last screw left the servo at kill_ns at the latest; screws it sent are also seen here.
  const auto screws = cell.screws();
  ASSERT_FALSE(screws.empty());
  int64_t last_screw_ns = 0;
  for (const auto& s : screws) {
    if (s.rx_ns <= kill_ns + 50'000'000) last_screw_ns = std::max(last_screw_ns, s.rx_ns);
  }
  const auto rows = cell.stop_and_read_cycles();
  const auto timing = test::stop_timing(rows, kill_ns);
  ASSERT_GT(timing.speed_before, 0.01) << "the arm was not moving when the servo was killed";
  ASSERT_TRUE(timing.onset_ns) << "the arm never slowed down";
  ASSERT_TRUE(timing.rest_ns) << "the arm never came to rest";
  const double onset_ms = (*timing.onset_ns - std::min(kill_ns, last_screw_ns)) / 1e6;
  EXPECT_LE(onset_ms, kDeadlineMs + kCycleMs + kSlackMs);
  ASSERT_LE(*gateway_rx_ns, static_cast<double>(kill_ns)) << "a screw arrived after the kill";
  const double gateway_onset_ms = (*timing.onset_ns - *gateway_rx_ns) / 1e6;
  EXPECT_LE(gateway_onset_ms, kDeadlineMs + kCycleMs + kGatewaySlackMs);
  // Not before the deadline either: a stop long before it would mean another link stopped it.
  EXPECT_GE((*timing.onset_ns - kill_ns) / 1e6, kDeadlineMs - 50.0);
  // Rest within the gateway's stop deceleration (6 rad/s^2 on the main axes, the slowest of
  // limits.stop_deceleration), plus the slack.
  const double allowed_rest_ms = 1e3 * timing.speed_before / 6.0 + kCycleMs + kSlackMs;
  EXPECT_LE((*timing.rest_ns - *timing.onset_ns) / 1e6, allowed_rest_ms);
  // The gateway answered every cycle: the controller's watchdog never had to act.
  for (const auto& r : rows) {
    ASSERT_EQ(r.faults & 1u, 0u) << "watchdog fired at cycle " << r.index;
  }
  std::printf(
      "{\"onset_ms\": %.1f, \"gateway_onset_ms\": %.1f, \"rest_ms\": %.1f, \"speed_rad_s\": "
      "%.3f}\n",
      onset_ms, gateway_onset_ms, (*timing.rest_ns - *timing.onset_ns) / 1e6, timing.speed_before);
}

TEST(StreamStops, SilentLinkCutStopsTheControllerByItselfAndNeedsAReArm) {
  // Controller: 5 missed cycles of 4 ms. Gateway: a State 100 ms late means a lost link.
  RobotCell cell({{}, {"controller.state_timeout_ms=100"}, "", true});
  test::Repeating stream(20ms, [&] { cell.publish_screw({0, 0.03, 0, 0, 0, 0}); });
  cell.arm();
  std::this_thread::sleep_for(1000ms);
  // The gateway reports the gaps in the stream it gets (screws every 20 ms here).
  const auto gap = cell.health_stat("robot_gateway", "screw_gap_max_ms");
  ASSERT_TRUE(gap) << "no screw_gap_max_ms in the gateway's Health";
  EXPECT_GT(*gap, 5.0);
  EXPECT_LT(*gap, 1000.0);
  const int64_t cut_ns = runtime::monotonic_ns();
  cell.relay().pause();
  ASSERT_TRUE(test::eventually(
      [&] {
        auto s = cell.status();
        return s && !s->controller_connected() && s->mode() != msg::ROBOT_ARMED;
      },
      5s))
      << cell.logs();
  const std::string reason = cell.stop_reason();
  EXPECT_NE(reason.find("controller link lost"), std::string::npos) << reason;
  std::this_thread::sleep_for(500ms);
  const int64_t resume_ns = runtime::monotonic_ns();
  cell.relay().resume();
  // Back, and screws still streaming: the gateway reconnects but stays stopped.
  ASSERT_TRUE(test::eventually(
      [&] {
        auto s = cell.status();
        return s && s->controller_connected();
      },
      10s))
      << cell.logs();
  std::this_thread::sleep_for(1000ms);
  EXPECT_NE(cell.mode(), msg::ROBOT_ARMED);
  const int64_t rearm_ns = runtime::monotonic_ns();
  cell.command(msg::OP_CLEAR, "robot_gateway");
  std::this_thread::sleep_for(200ms);
  cell.arm();
  std::this_thread::sleep_for(1000ms);
  stream.stop();
  const auto rows = cell.stop_and_read_cycles();
  // The controller stopped by itself: its watchdog fault appears after the cut, and the arm
  // was at rest before the link came back (no State could even reach the gateway).
  bool watchdog = false;
  for (const auto& r : rows) {
    if (r.t_ns > cut_ns && (r.faults & 1u)) watchdog = true;
  }
  EXPECT_TRUE(watchdog) << "robot_sim's watchdog did not fire";
  const auto timing = test::stop_timing(rows, cut_ns);
  ASSERT_GT(timing.speed_before, 0.005);
  ASSERT_TRUE(timing.onset_ns);
  // 5 missed cycles of 4 ms, plus slack.
  EXPECT_LE((*timing.onset_ns - cut_ns) / 1e6, 5 * kCycleMs + kCycleMs + kSlackMs);
  double moved_before_rearm = 0, moved_after_rearm = 0;
  for (const auto& r : rows) {
    if (r.t_ns > resume_ns && r.t_ns < rearm_ns)
      moved_before_rearm = std::max(moved_before_rearm, r.speed());
    if (r.t_ns > rearm_ns + 300'000'000) moved_after_rearm = std::max(moved_after_rearm, r.speed());
  }
  EXPECT_EQ(moved_before_rearm, 0.0) << "the arm moved after the link returned, before a re-arm";
  EXPECT_GT(moved_after_rearm, 0.005) << "clear + arm did not bring the motion back";
}

}  // namespace
}  // namespace vigor::safety
