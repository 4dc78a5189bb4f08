// ArmInterlocks alone: parsing, a stat that must be exactly 1, a heartbeat too old or missing.
#include <gtest/gtest.h>

#include "vigor/robot_gateway/arm_interlocks.hpp"

namespace vigor::robot_gateway {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

TEST(ArmInterlocks, ParsesComponentDotStatAndRefusesTheRest) {
  const auto list = parse_interlocks(" goal_transfer.goal_ready , a.b.c ");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].component, "goal_transfer");
  EXPECT_EQ(list[0].stat, "goal_ready");
  EXPECT_EQ(list[1].component, "a");
  EXPECT_EQ(list[1].stat, "b.c");
  EXPECT_TRUE(parse_interlocks("").empty());
  EXPECT_TRUE(parse_interlocks("none").empty());
  EXPECT_THROW(parse_interlocks("goal_ready"), std::invalid_argument);
  EXPECT_THROW(parse_interlocks("goal_transfer."), std::invalid_argument);
}

TEST(ArmInterlocks, HoldOnlyWhileTheStatIsOneAndTheHeartbeatFresh) {
  ArmInterlocks locks(parse_interlocks("goal_transfer.goal_ready"), 2 * kSecond);
  EXPECT_NE(locks.why_not(10 * kSecond).find("no heartbeat yet"), std::string::npos);
  locks.heard("other", {{"goal_ready", 1}}, "", 10 * kSecond);  // not the one
  EXPECT_NE(locks.why_not(10 * kSecond), "");
  locks.heard("goal_transfer", {{"goal_ready", 0.5}}, "half ready", 10 * kSecond);
  EXPECT_NE(locks.why_not(10 * kSecond).find("(half ready)"), std::string::npos);
  locks.heard("goal_transfer", {{"goal_ready", 1}}, "", 10 * kSecond);
  EXPECT_EQ(locks.why_not(11 * kSecond), "");
  EXPECT_NE(locks.why_not(13 * kSecond).find("no heartbeat for 3.0 s"), std::string::npos);
  locks.heard("goal_transfer", {}, "restarted", 13 * kSecond);
  EXPECT_NE(locks.why_not(13 * kSecond), "") << "a stat missing does not hold";
}

}  // namespace
}  // namespace vigor::robot_gateway
