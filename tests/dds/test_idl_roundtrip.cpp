// Every IDL type makes a round trip through a second process (echo_peer) and comes back equal.
#include <gtest/gtest.h>

#include <mutex>
#include <optional>

#include "roundtrip_types.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor::runtime;
using vigor::test::eventually;

class IdlRoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    peer_ = std::make_unique<ChildProcess>(ProcessSpec{
        {vigor::test::bin("vigor_test_echo_peer"), "--domain",
         std::to_string(vigor::test::domain_id())},
        {},
        {},
        {}});
    participant_ = std::make_unique<Participant>(
        ParticipantOptions{"roundtrip_test", vigor::test::domain_id(), "", "vigor_participant"});
  }
  void TearDown() override {
    participant_.reset();
    const auto status = peer_->stop();
    EXPECT_TRUE(status.success()) << "echo peer: " << status.describe();
  }

  template <class Msg>
  void expect_round_trip(const std::string& name, const Msg& sample) {
    std::mutex mutex;
    std::optional<Msg> echoed;
    Subscriber<Msg> sub(*participant_, "rt/out/" + name, QosKind::kState,
                        [&](const Msg& m, const SampleMeta&) {
                          std::lock_guard lock(mutex);
                          echoed = m;
                        });
    Publisher<Msg> pub(*participant_, "rt/in/" + name, QosKind::kState);
    ASSERT_TRUE(eventually([&] { return pub.matched() > 0 && sub.matched() > 0; }))
        << name << ": the echo peer never matched";
    // Publish until the echo arrives: the peer's reader may match a little after ours.
    ASSERT_TRUE(eventually([&] {
      pub.publish(sample);
      std::lock_guard lock(mutex);
      return echoed.has_value();
    })) << name << ": no echo";
    std::lock_guard lock(mutex);
    EXPECT_TRUE(*echoed == sample) << name << " changed on its round trip";
  }

  std::unique_ptr<ChildProcess> peer_;
  std::unique_ptr<Participant> participant_;
};

TEST_F(IdlRoundTrip, EveryCompactTypeComesBackEqual) {
  vigor::test::for_each_sample(
      [&](const std::string& name, const auto& sample) { expect_round_trip(name, sample); });
}

TEST_F(IdlRoundTrip, PlainImageFrameComesBackEqualThroughLoans) {
  auto expected = std::make_unique<vigor::msg::ImageFrame>();
  vigor::test::fill_image_frame(*expected);
  std::mutex mutex;
  bool equal = false;
  bool received = false;
  Subscriber<vigor::msg::ImageFrame> sub(
      *participant_, "rt/out/ImageFrame", QosKind::kImageFrame,
      [&](const vigor::msg::ImageFrame& m, const SampleMeta&) {
        std::lock_guard lock(mutex);
        received = true;
        equal = (m == *expected);
      });
  Publisher<vigor::msg::ImageFrame> pub(*participant_, "rt/in/ImageFrame", QosKind::kImageFrame);
  ASSERT_TRUE(eventually([&] { return pub.matched() > 0 && sub.matched() > 0; }));
  ASSERT_TRUE(eventually([&] {
    if (auto* loan = pub.loan()) {
      *loan = *expected;
      pub.publish_loan(loan);
    }
    std::lock_guard lock(mutex);
    return received;
  }));
  std::lock_guard lock(mutex);
  EXPECT_TRUE(equal) << "the 5 MP frame changed on its round trip";
}
