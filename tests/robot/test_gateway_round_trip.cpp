// The gateway times each screw by the joint state it echoes (round_trip.hpp): a screw that took
// longer than screw.max_round_trip_ms, that echoes nothing, or that echoes a state this gateway
// never published, is never acted on and latches a stop when armed. Measured on the gateway's
// clock alone, so no offset between the hosts' clocks can make a late screw look fresh.
#include <gtest/gtest.h>

#include "gateway_fixture.hpp"

namespace vigor::robot_gateway {
namespace {

using namespace std::chrono_literals;
using testing::camera_screw;
using testing::IdealController;
using testing::parameters_with;

struct EchoingCell {
  explicit EchoingCell(const char* max_round_trip = "screw.max_round_trip_ms=200")
      : core(parameters_with({max_round_trip}), clock),
        controller(core, clock, kinematics::rx90_ready_joints()) {
    step();
  }
  // One controller cycle, and the joint state the gateway publishes after it.
  void step() {
    controller.step();
    stamp = 1'700'000'000'000'000'000 + clock.now().count();  // a wall-clock-like stamp
    core.joint_state_published(stamp);
  }
  ScrewInput screw(int64_t echo) const {
    ScrewInput s = camera_screw(0, 0, 0.02, 0, 0, 0.05);
    s.joint_state_stamp_ns = echo;
    return s;
  }
  FakeClock clock;
  GatewayCore core;
  IdealController controller;
  int64_t stamp = 0;
};

TEST(GatewayRoundTrip, AScrewEchoingARecentStateDrivesTheArm) {
  EchoingCell cell;
  for (int i = 0; i < 10; ++i) cell.step();
  ASSERT_TRUE(cell.core.arm().accepted());
  for (int i = 0; i < 100; ++i) {
    if (i % 10 == 0) {
      // The servo heard the state of 5 cycles ago (20 ms round trip).
      ASSERT_TRUE(cell.core.submit_screw(cell.screw(cell.stamp - 5 * 4'000'000)).accepted())
          << cell.core.status().stop_reason;
    }
    cell.step();
  }
  ScrewInput s = cell.screw(cell.stamp);
  EXPECT_TRUE(cell.core.submit_screw(s).accepted()) << cell.core.status().stop_reason;
  cell.step();
  EXPECT_EQ(cell.core.status().mode, Mode::kArmed);
  EXPECT_GT(cell.controller.v().norm(), 0.0) << "the arm moves on fresh screws";
  EXPECT_GE(cell.core.take_round_trip_max_ms(), 0.0);
  EXPECT_EQ(cell.core.status().screws_stale, 0u);
}

TEST(GatewayRoundTrip, AScrewOlderThanTheLimitLatchesAStopAndIsNeverActedOn) {
  EchoingCell cell;
  ASSERT_TRUE(cell.core.arm().accepted());
  for (int i = 0; i < 60; ++i) {
    if (i % 10 == 0) cell.core.submit_screw(cell.screw(cell.stamp));
    cell.step();
  }
  ASSERT_GT(cell.controller.v().norm(), 0.0);
  // The state echoed was published 76 cycles (304 ms) before the screw arrives: a path that
  // delays each way by 150 ms.
  const int64_t old_stamp = cell.stamp;
  for (int i = 0; i < 76; ++i) {
    if (i % 10 == 0) cell.core.submit_screw(cell.screw(cell.stamp));  // fresh ones meanwhile
    cell.step();
  }
  const JointVector before = cell.controller.v();
  const Outcome o = cell.core.submit_screw(cell.screw(old_stamp));
  EXPECT_EQ(o.kind, Outcome::kRefused);
  EXPECT_NE(o.reason.find("round trip 304"), std::string::npos) << o.reason;
  EXPECT_EQ(cell.core.status().screws_stale, 1u);
  EXPECT_NE(cell.core.status().stop_reason.find("stale screw"), std::string::npos);
  // From the next cycle the arm slows down, never faster than before, until it is at rest.
  cell.step();
  EXPECT_LT(cell.controller.v().norm(), before.norm());
  for (int i = 0; i < 200; ++i) {
    cell.core.submit_screw(cell.screw(cell.stamp));  // fresh screws no longer move it
    cell.step();
  }
  EXPECT_EQ(cell.controller.v(), JointVector::Zero());
  EXPECT_EQ(cell.core.status().mode, Mode::kFault) << "stays stopped until an operator clears";
  EXPECT_EQ(cell.core.arm().kind, Outcome::kRefused) << "a latched stop must be cleared first";
  ASSERT_TRUE(cell.core.clear().accepted());
  ASSERT_TRUE(cell.core.arm().accepted());
  EXPECT_TRUE(cell.core.submit_screw(cell.screw(cell.stamp)).accepted());
}

TEST(GatewayRoundTrip, NoEchoOrAForeignEchoIsNotTrusted) {
  for (const int64_t echo : {int64_t{0}, int64_t{42}}) {
    EchoingCell cell;
    ASSERT_TRUE(cell.core.arm().accepted());
    const Outcome o = cell.core.submit_screw(cell.screw(echo));
    EXPECT_EQ(o.kind, Outcome::kRefused) << "echo " << echo;
    EXPECT_NE(o.reason.find("echoes no robot/joint_state"), std::string::npos) << o.reason;
    cell.step();
    EXPECT_NE(cell.core.status().mode, Mode::kArmed);
    EXPECT_EQ(cell.controller.v(), JointVector::Zero());
  }
}

// A state remembered no longer than the ring holds: 1024 states at 4 ms.
TEST(GatewayRoundTrip, AnEchoBeyondTheMemoryIsForeign) {
  RoundTripClock clock(4);
  for (int i = 1; i <= 6; ++i) clock.published(i, Nanoseconds(i * 4'000'000));
  EXPECT_FALSE(clock.round_trip(1, 30ms).has_value());
  EXPECT_FALSE(clock.round_trip(2, 30ms).has_value());
  ASSERT_TRUE(clock.round_trip(3, 30ms).has_value());
  EXPECT_EQ(*clock.round_trip(3, 30ms), 18ms);
  EXPECT_EQ(*clock.round_trip(6, 30ms), 6ms);
}

TEST(GatewayRoundTrip, ZeroSwitchesTheCheckOffForSendersThatCannotEcho) {
  EchoingCell cell("screw.max_round_trip_ms=0");
  ASSERT_TRUE(cell.core.arm().accepted());
  EXPECT_TRUE(cell.core.submit_screw(cell.screw(0)).accepted());
}

}  // namespace
}  // namespace vigor::robot_gateway
