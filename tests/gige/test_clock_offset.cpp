#include <gtest/gtest.h>

#include <random>
#include <vigor/camera_gige/clock_offset.hpp>

namespace {

using vigor::camera_gige::ClockOffsetEstimator;
constexpr std::int64_t kMs = 1'000'000;

TEST(ClockOffset, JitterDoesNotMoveTheEstimate) {
  // A window longer than the run: no sample ages out, so only new minima may move the estimate.
  ClockOffsetEstimator estimator(30'000 * kMs);
  const std::int64_t offset = 1'700'000'000'000'000'000;  // host clock ahead of the camera's
  std::mt19937 rng(7);
  std::exponential_distribution<double> delay_ms(1.0);  // mean 1 ms, occasionally many ms
  const std::int64_t min_delay = kMs / 5;               // 0.2 ms floor of the path
  std::int64_t last_offset_estimate = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::int64_t camera = 5'000 * kMs + i * 10 * kMs;  // 100 Hz
    const std::int64_t delay = min_delay + static_cast<std::int64_t>(delay_ms(rng) * kMs);
    const std::int64_t host = estimator.to_host(camera, camera + offset + delay);
    EXPECT_GE(host - camera, offset + min_delay);  // never earlier than the true offset
    if (i > 100) {
      // After a second of samples the estimate sits within 0.1 ms of offset + min delay ...
      EXPECT_LT(host - camera - offset - min_delay, kMs / 10) << "frame " << i;
      // ... and a late frame (big delay) does not drag it along.
      if (last_offset_estimate != 0) {
        EXPECT_LE(estimator.offset_ns(), last_offset_estimate);
      }
      last_offset_estimate = estimator.offset_ns();
    }
  }
}

TEST(ClockOffset, MapsEachFrameByTheSameOffset) {
  ClockOffsetEstimator estimator(1'000 * kMs);
  // Constant delay: host time of a frame is its camera time + offset + delay exactly.
  for (int i = 0; i < 10; ++i) {
    const std::int64_t camera = i * 33 * kMs;
    EXPECT_EQ(estimator.to_host(camera, camera + 42 * kMs), camera + 42 * kMs);
  }
  EXPECT_EQ(estimator.offset_ns(), 42 * kMs);
}

TEST(ClockOffset, FollowsDriftWithinItsWindow) {
  const std::int64_t window = 1'000 * kMs;
  ClockOffsetEstimator estimator(window);
  // Camera clock slow by 100 ppm: the offset grows 0.1 ms per second of host time.
  for (int i = 0; i < 1000; ++i) {
    const std::int64_t host = i * 10 * kMs;
    const std::int64_t true_offset = host / 10'000;
    const std::int64_t camera = host - true_offset;
    const std::int64_t mapped = estimator.to_host(camera, host);
    // The minimum over the window lags the drift by at most one window's worth of it.
    EXPECT_LE(host - mapped, window / 10'000 + 1) << "sample " << i;
    EXPECT_GE(host - mapped, 0);
  }
}

TEST(ClockOffset, ResetForgetsTheOldCameraClock) {
  ClockOffsetEstimator estimator(10'000 * kMs);
  estimator.to_host(0, 500 * kMs);
  EXPECT_TRUE(estimator.has_estimate());
  estimator.reset();
  EXPECT_FALSE(estimator.has_estimate());
  // A restarted camera whose offset is larger must not be mapped with the old, smaller one.
  EXPECT_EQ(estimator.to_host(0, 900 * kMs), 900 * kMs);
}

}  // namespace
