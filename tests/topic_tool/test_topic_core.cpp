// The DDS-free core of vigor_topic: rate statistics and sample lines.
#include <gtest/gtest.h>

#include <cmath>

#include "serialized.hpp"
#include "vigor/topic_tool/rate_stats.hpp"
#include "vigor/topic_tool/sample_formatter.hpp"

using namespace vigor::topic_tool;

TEST(RateStats, SteadyRateHasNoJitter) {
  RateStats stats(100);
  EXPECT_FALSE(stats.report());
  for (int i = 0; i < 51; ++i) stats.add(1'000'000'000LL + i * 20'000'000LL);  // 50 Hz
  const auto r = *stats.report();
  EXPECT_NEAR(r.rate_hz, 50.0, 1e-9);
  EXPECT_NEAR(r.mean_s, 0.02, 1e-12);
  EXPECT_NEAR(r.min_s, 0.02, 1e-12);
  EXPECT_NEAR(r.max_s, 0.02, 1e-12);
  EXPECT_NEAR(r.std_s, 0.0, 1e-12);
  EXPECT_EQ(r.intervals, 50u);
  EXPECT_EQ(stats.total(), 51u);
}

TEST(RateStats, JitterAndWindow) {
  RateStats stats(4);
  // Intervals 10, 30, 10, 30, 10, 30 ms: the window keeps the last 4.
  int64_t t = 0;
  stats.add(t);
  for (int i = 0; i < 6; ++i) stats.add(t += (i % 2 ? 30'000'000 : 10'000'000));
  const auto r = *stats.report();
  EXPECT_EQ(r.intervals, 4u);
  EXPECT_NEAR(r.mean_s, 0.02, 1e-12);
  EXPECT_NEAR(r.rate_hz, 50.0, 1e-9);
  EXPECT_NEAR(r.min_s, 0.01, 1e-12);
  EXPECT_NEAR(r.max_s, 0.03, 1e-12);
  EXPECT_NEAR(r.std_s, 0.01, 1e-12);
  EXPECT_EQ(stats.total(), 7u);
}

TEST(RateStats, ClockSetBackRestartsTheWindow) {
  RateStats stats(10);
  stats.add(5'000'000'000LL);
  stats.add(5'100'000'000LL);
  stats.add(1'000'000'000LL);  // clock stepped back
  EXPECT_FALSE(stats.report());
  stats.add(1'250'000'000LL);
  EXPECT_NEAR(stats.report()->rate_hz, 4.0, 1e-9);
  EXPECT_THROW(RateStats(0), std::invalid_argument);
}

TEST(SampleFormatter, OneCompactLinePerSampleInDeclarationOrder) {
  const auto pose = vigor::test::sample_tracked_pose();
  SampleFormatter f("vigor::msg::TrackedPose", {});
  const std::string line = f.format(vigor::test::serialize(pose));
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_EQ(line.rfind("{\"header\":{\"stamp_ns\":1700000000123456792,", 0), 0u) << line;
  EXPECT_EQ(vigor::idl_reflect::Json::parse(line), vigor::test::expected(pose));
}

TEST(SampleFormatter, FieldAndInfo) {
  const auto pose = vigor::test::serialize(vigor::test::sample_tracked_pose());
  EXPECT_EQ(SampleFormatter("vigor::msg::TrackedPose", {"translation[2]"}).format(pose), "0.3");
  EXPECT_EQ(SampleFormatter("vigor::msg::TrackedPose", {"reason"}).format(pose),
            "\"too few inliers\"");
  EXPECT_EQ(
      SampleFormatter("vigor::msg::TrackedPose", {"header.seq", false, true}).format(pose, 5, 7),
      "{\"source_stamp_ns\":5,\"reception_stamp_ns\":7,\"value\":45}");
}

TEST(SampleFormatter, ImageDataSummarisedUnlessFull) {
  const auto image = vigor::test::serialize(vigor::test::sample_image());
  const auto brief =
      vigor::idl_reflect::Json::parse(SampleFormatter("vigor::msg::Image", {}).format(image));
  EXPECT_EQ(brief["data"]["length"], 3072);
  const auto full =
      vigor::idl_reflect::Json::parse(SampleFormatter("vigor::msg::Image", {"", true}).format(image));
  EXPECT_EQ(full["data"].size(), 3072u);
}

TEST(SampleFormatter, InvalidUtf8IsReplacedNotThrown) {
  auto status = vigor::test::sample_robot_status();
  status.stop_reason(std::string("bad \xff byte"));
  const std::string line = SampleFormatter("vigor::msg::RobotStatus", {"stop_reason"})
                               .format(vigor::test::serialize(status));
  EXPECT_EQ(line, "\"bad \xEF\xBF\xBD byte\"");
}

TEST(SampleFormatter, UnknownTypeOrFieldIsExplained) {
  try {
    SampleFormatter("acme::Widget", {});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no IDL schema for type 'acme::Widget'"),
              std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--idl FILE"), std::string::npos);
  }
  EXPECT_THROW(SampleFormatter("vigor::msg::TrackedPose", {"header.nope"}),
               vigor::idl_reflect::PathError);
  // A type of its own IDL.
  SampleFormatter widget("acme::Widget", {}, "module acme { struct Widget { short s; }; };",
                         "widget.idl");
  const std::vector<uint8_t> payload{0x00, 0x01, 0x00, 0x00, 0x2a, 0x00};
  EXPECT_EQ(widget.format(payload), "{\"s\":42}");
  EXPECT_THROW(SampleFormatter("acme::Gadget", {}, "module acme { struct Widget { short s; }; };"),
               std::runtime_error);
}
