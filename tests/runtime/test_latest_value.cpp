// LatestValue: the real-time side posts without waiting for the consumer, the consumer gets the
// newest value, and close() wakes a waiting consumer.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "vigor/runtime/latest_value.hpp"

namespace vigor::runtime {
namespace {

using namespace std::chrono_literals;

TEST(LatestValue, TheConsumerGetsTheNewestAndOlderOnesAreCountedAsOverwritten) {
  LatestValue<int> slot;
  for (int i = 1; i <= 5; ++i) slot.post(i);
  EXPECT_EQ(slot.overwritten(), 4u);
  EXPECT_EQ(slot.take(0ms), 5);
  EXPECT_FALSE(slot.take(10ms)) << "taken once only";
}

TEST(LatestValue, PostingNeverWaitsForASlowConsumer) {
  LatestValue<int> slot;
  std::thread slow([&] {
    for (int i = 0; i < 3; ++i) {
      if (slot.take(1000ms)) std::this_thread::sleep_for(100ms);  // a DDS write that stalls
    }
  });
  // 1000 posts while the consumer sleeps: had a post waited for the take, at most a few would
  // have been overwritten (and this would take 100 s).
  for (int i = 0; i < 1000; ++i) slot.post(i);
  slot.close();
  slow.join();
  EXPECT_GE(slot.overwritten(), 990u);
}

TEST(LatestValue, CloseWakesAWaitingConsumer) {
  LatestValue<int> slot;
  std::optional<int> got = 7;
  std::thread waiter([&] { got = slot.take(60s); });
  std::this_thread::sleep_for(50ms);
  slot.close();
  waiter.join();  // long before 60 s
  EXPECT_FALSE(got);
}

}  // namespace
}  // namespace vigor::runtime
