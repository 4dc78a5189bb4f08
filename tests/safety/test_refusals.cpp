// Commands that must never reach a joint, each safety link tested with the others out of the
// way, every part in its own process:
//  - a NaN screw between valid ones: refused, the armed arm stopped and kept stopped although
//    valid screws go on (the command deadline is off, so it cannot be what stops the arm);
//  - a screw that drives joint 1 into its limit: the gateway halts it at its margin, short of
//    the controller's own hard limit (singularity guard off; screws keep coming);
//  - the tracker reports LOST: the servo sends zero screws at once, although the LOST poses
//    keep coming (the servo's pose timeout is 10 s, so staleness cannot be what stops it);
//  - a screw whose round trip (the joint state it echoes) took 300 ms: refused as stale, a
//    latched stop, although fresh screws go on (the deadline is off).
#include <gtest/gtest.h>

#include <deque>
#include <mutex>
#include <numbers>
#include <sstream>

#include "vigor/controller_link/protocol.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/msg_convert/convert.hpp"
#include "vigor/robot_gateway/motion_guards.hpp"
#include "vigor/test/robot_cell.hpp"

namespace vigor::safety {
using namespace std::chrono_literals;
using test::CellOptions;
using RobotCell = test::RobotCell;
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
double deg(double d) { return d * std::numbers::pi / 180; }

TEST(Refusals, NanScrewIsRefusedAndTheArmStaysStoppedDespiteValidScrews) {
  RobotCell cell({{}, {"guards.deadline=false"}, "", false});
  std::atomic<int> phase{0};  // 0: valid, 1: one NaN, then valid again
  test::Repeating stream(20ms, [&] {
    if (phase == 1) {
      cell.publish_screw({0, kNan, 0, 0, 0, 0});
      phase = 2;
    } else {
      cell.publish_screw({0, 0.03, 0, 0, 0, 0});
    }
  });
  cell.arm();
  std::this_thread::sleep_for(1000ms);
  const int64_t nan_ns = runtime::monotonic_ns();
  phase = 1;
  ASSERT_TRUE(test::eventually([&] { return cell.mode() == msg::ROBOT_FAULT; }, 3s)) << cell.logs();
  std::this_thread::sleep_for(1500ms);  // valid screws keep coming
  stream.stop();
  const auto status = cell.status();
  ASSERT_TRUE(status);
  EXPECT_GE(status->commands_refused(), 1u);
  EXPECT_NE(status->stop_reason().to_string().find("refused screw"), std::string::npos)
      << status->stop_reason().to_string();
  EXPECT_TRUE(status->controller_connected()) << "the NaN broke the controller link";
  const auto rows = cell.stop_and_read_cycles();
  const auto timing = test::stop_timing(rows, nan_ns);
  ASSERT_GT(timing.speed_before, 0.005) << "the arm was not moving";
  ASSERT_TRUE(timing.rest_ns) << "the arm did not stop";
  double moved_late = 0;
  for (const auto& r : rows) {
    for (double v : r.qdot) ASSERT_TRUE(std::isfinite(v)) << "cycle " << r.index;
    for (double q : r.q) ASSERT_TRUE(std::isfinite(q)) << "cycle " << r.index;
    if (r.t_ns > *timing.rest_ns) moved_late = std::max(moved_late, r.speed());
    ASSERT_EQ(r.faults & (controller_link::fault::kProtocolError | controller_link::fault::kClientLost), 0u)
        << "cycle " << r.index;
  }
  EXPECT_EQ(moved_late, 0.0) << "valid screws after the NaN moved the arm again";
}

// A screw that answers a joint state published 300 ms before it arrived (a link that delays
// each way by 150 ms): refused as stale, a latched stop, and fresh screws after it do not move
// the arm again. The deadline is off, so only the round-trip check can stop it.
TEST(Refusals, StaleScrewIsRefusedByItsRoundTripAndLatchesAStop) {
  RobotCell cell({{}, {"guards.deadline=false"}, "", false});
  std::mutex history_mutex;
  std::deque<std::pair<int64_t, int64_t>> heard;  // (monotonic, joint stamp)
  std::atomic<bool> stale{false};
  test::Repeating stream(20ms, [&] {
    const int64_t now = runtime::monotonic_ns();
    std::lock_guard lock(history_mutex);
    heard.emplace_back(now, cell.newest_joint_stamp());
    while (heard.size() > 1 && heard[1].first <= now - 300'000'000) heard.pop_front();
    if (stale && heard.front().first <= now - 300'000'000) {
      cell.publish_screw({0, 0.03, 0, 0, 0, 0}, "camera", heard.front().second);
      stale = false;
    } else {
      cell.publish_screw({0, 0.03, 0, 0, 0, 0});
    }
  });
  cell.arm();
  std::this_thread::sleep_for(1000ms);
  const int64_t stale_ns = runtime::monotonic_ns();
  stale = true;
  ASSERT_TRUE(test::eventually([&] { return cell.mode() == msg::ROBOT_FAULT; }, 3s)) << cell.logs();
  std::this_thread::sleep_for(1500ms);  // fresh screws keep coming
  stream.stop();
  const auto status = cell.status();
  ASSERT_TRUE(status);
  EXPECT_NE(status->stop_reason().to_string().find("stale screw: round trip"), std::string::npos)
      << status->stop_reason().to_string();
  const auto rows = cell.stop_and_read_cycles();
  const auto timing = test::stop_timing(rows, stale_ns);
  ASSERT_GT(timing.speed_before, 0.005) << "the arm was not moving";
  ASSERT_TRUE(timing.rest_ns) << "the arm did not stop";
  double moved_late = 0;
  for (const auto& r : rows) {
    if (r.t_ns > *timing.rest_ns) moved_late = std::max(moved_late, r.speed());
  }
  EXPECT_EQ(moved_late, 0.0) << "fresh screws after the stale one moved the arm again";
}

TEST(Refusals, JointLimitApproachedUnderAScrewHaltsAtTheMargin) {
  // Joint 1 at 150 deg (limit 160); a screw turning the arm about base z drives it into the
  // limit. The controller holds a joint at its hard limit by itself; the gateway must halt it
  // earlier, at limits upper - halt_margin (0.05 rad).
  kinematics::JointVector q0 = kinematics::rx90_ready_joints();
  q0[0] = deg(150);
  std::ostringstream joints;
  for (int i = 0; i < 6; ++i) joints << (i ? "," : "") << q0[i];
  RobotCell cell({{}, {"guards.singularity=false"}, joints.str(), false});
  const auto arm = kinematics::rx90_model();
  Eigen::Isometry3d camera_from_flange = Eigen::Isometry3d::Identity();
  camera_from_flange.translation() = Eigen::Vector3d(0, 0.08, -0.05);  // the gateway's default
  const Eigen::Isometry3d base_from_camera =
      arm.base_from_flange(q0) * camera_from_flange.inverse();
  const Eigen::Matrix3d R = base_from_camera.linear();
  const Eigen::Vector3d p = base_from_camera.translation();
  const Eigen::Vector3d w_base(0, 0, 0.3);  // rad/s about base z
  const Eigen::Vector3d w = R.transpose() * w_base;
  const Eigen::Vector3d v = R.transpose() * w_base.cross(p);
  test::Repeating stream(20ms, [&] { cell.publish_screw({v[0], v[1], v[2], w[0], w[1], w[2]}); });
  cell.arm();
  bool limited = false;
  test::eventually(
      [&] {
        auto s = cell.status();
        limited = limited || (s && (s->active_limits() & robot_gateway::limit::kJointPosition));
        return false;
      },
      4000ms);
  stream.stop();
  EXPECT_EQ(cell.mode(), msg::ROBOT_ARMED) << "a halt at a joint limit is not a fault";
  const auto rows = cell.stop_and_read_cycles();
  ASSERT_FALSE(rows.empty());
  const double upper = kinematics::rx90_description().limits.upper[0];
  double q1_max = -10;
  for (const auto& r : rows) q1_max = std::max(q1_max, r.q[0]);
  EXPECT_GT(q1_max, deg(155)) << "the screw did not drive joint 1 towards its limit";
  EXPECT_LE(q1_max, upper - 0.05 + 0.002) << "joint 1 passed the gateway's halt margin";
  EXPECT_EQ(rows.back().speed(), 0.0);
  int held_by_controller = 0;
  for (const auto& r : rows) held_by_controller += (r.faults & controller_link::fault::kJointLimit) ? 1 : 0;
  EXPECT_EQ(held_by_controller, 0) << "cycles in which the controller had to hold a limit";
  EXPECT_TRUE(limited) << "RobotStatus never reported the joint-limit guard";
}

TEST(Refusals, TrackerLostGivesZeroScrewsAtOnce) {
  RobotCell cell({{}, {}, "", false});
  cell.start_servo({"pose_timeout_ms=10000"});
  ASSERT_TRUE(test::eventually([&] { return cell.pose_publisher().matched() > 0; }, 10s))
      << cell.logs();
  auto pose = [](double x) {
    Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
    e.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitY()).toRotationMatrix();
    e.translation() = Eigen::Vector3d(x, 0, 0.35);
    return e;
  };
  uint64_t seq = 0;
  auto publish = [&](const Eigen::Isometry3d& e, msg::TrackingStatus status) {
    msg::TrackedPose m;
    m.header().stamp_ns(runtime::now_ns());
    m.header().frame_id("camera");
    m.header().seq(++seq);
    m.image_seq(seq);
    msg_convert::set_pose(m, e);
    m.status(status);
    if (status != msg::TRACKING_OK) m.reason("test: lost");
    cell.pose_publisher().publish(m);
    std::this_thread::sleep_for(40ms);
  };
  // pose_servo teaches from the mean of a window of poses and needs >= 10 of them.
  for (int i = 0; i < 20; ++i) publish(pose(0), msg::TRACKING_OK);
  cell.command(msg::OP_TEACH, "pose_servo");
  ASSERT_TRUE(test::eventually(
      [&] { return cell.servo().find(std::regex("(target taught)"), 1).has_value(); }, 5s))
      << cell.logs();
  for (int i = 0; i < 10; ++i) publish(pose(0.03), msg::TRACKING_OK);
  const uint64_t first_lost = seq + 1;
  for (int i = 0; i < 10; ++i) publish(pose(0.03), msg::TRACKING_LOST);
  std::this_thread::sleep_for(200ms);
  const auto screws = cell.screws();
  int moving_before = 0, answered_lost = 0;
  for (const auto& s : screws) {
    const auto& m = s.screw;
    const double speed = std::abs(m.linear()[0]) + std::abs(m.linear()[1]) +
                         std::abs(m.linear()[2]) + std::abs(m.angular()[0]) +
                         std::abs(m.angular()[1]) + std::abs(m.angular()[2]);
    if (m.source_image_seq() + 1 == first_lost && speed > 1e-4) ++moving_before;
    if (m.source_image_seq() >= first_lost) {
      ++answered_lost;
      EXPECT_EQ(speed, 0.0) << "a screw answering LOST image " << m.source_image_seq();
    }
  }
  EXPECT_GT(moving_before, 0) << "the servo was not moving before the loss";
  EXPECT_GE(answered_lost, 10);
}

}  // namespace
}  // namespace vigor::safety
