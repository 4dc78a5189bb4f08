// RemoteClock: another host's stamps on this host's clock, whatever the offset between the two.
#include <gtest/gtest.h>

#include <random>

#include "vigor/runtime/remote_clock.hpp"

namespace vigor::runtime {
namespace {

constexpr int64_t kMs = 1'000'000;

// A host 500 ms ahead (or behind) of this one, samples every 4 ms with a transit of 0.2 to 3 ms:
// the mapped stamps land within the quickest transit of the true instant.
TEST(RemoteClock, RemovesTheOffsetToWithinTheQuickestTransit) {
  for (const int64_t offset : {500 * kMs, -500 * kMs, int64_t{0}}) {
    RemoteClock clock;
    std::mt19937 rng(7);
    std::uniform_int_distribution<int64_t> transit(200'000, 3 * kMs);
    int64_t worst = 0;
    for (int i = 0; i < 2000; ++i) {
      const int64_t sent_here = 1'000'000 * kMs + i * 4 * kMs;  // this host's clock at sending
      const int64_t stamp = sent_here + offset;                 // what the other host stamped
      clock.observe(stamp, sent_here + transit(rng));
      if (i > 50) worst = std::max(worst, std::abs(clock.to_local(stamp) - sent_here));
    }
    EXPECT_LT(worst, 400'000) << "offset " << offset;
  }
}

TEST(RemoteClock, FollowsAStepOfTheOtherClockWithinTheWindow) {
  RemoteClock clock(1000 * kMs);
  int64_t t = 0;
  for (int i = 0; i < 500; ++i, t += 4 * kMs) clock.observe(t + 100 * kMs, t + kMs / 2);
  EXPECT_NEAR(static_cast<double>(*clock.offset_ns()), -99.5 * kMs, 1e3);
  // The other host's clock steps back by 300 ms: after one window the new offset holds.
  for (int i = 0; i < 500; ++i, t += 4 * kMs) clock.observe(t - 200 * kMs, t + kMs / 2);
  EXPECT_NEAR(static_cast<double>(*clock.offset_ns()), 200.5 * kMs, 1e3);
}

TEST(RemoteClock, WithoutSamplesStampsAreLeftAsTheyAre) {
  RemoteClock clock;
  EXPECT_FALSE(clock.offset_ns().has_value());
  EXPECT_EQ(clock.to_local(12345), 12345);
}

}  // namespace
}  // namespace vigor::runtime
