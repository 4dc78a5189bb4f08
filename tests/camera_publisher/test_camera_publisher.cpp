// CameraPublisher: what a reader of camera/<id>/frame and camera/<id>/image receives, that the
// compact image costs nothing without a reader, and that every drop is counted and seen as a gap.
#include <gtest/gtest.h>

#include <cstring>
#include <mutex>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "vigor/camera_publisher/camera_publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/test/test_env.hpp"

namespace {

using namespace std::chrono_literals;
using vigor::camera_publisher::CameraPublisher;
using vigor::camera_publisher::PixelView;
using vigor::runtime::Participant;
using vigor::runtime::QosKind;
using vigor::runtime::SampleMeta;
using vigor::runtime::Subscriber;
namespace msg = vigor::msg;

// What a reader saw of one frame, copied out of the loan.
struct SeenFrame {
  int64_t stamp_ns = 0;
  uint64_t seq = 0;
  std::string frame_id, encoding;
  uint32_t width = 0, height = 0, step = 0;
  std::vector<uint8_t> data;
};

std::string c_string(const char* s, size_t n) { return std::string(s, strnlen(s, n)); }

vigor::runtime::ParticipantOptions on_test_domain(const std::string& name) {
  vigor::runtime::ParticipantOptions o;
  o.name = name;
  o.domain_id = vigor::test::domain_id();
  return o;
}

class CameraPublisherTest : public ::testing::Test {
 protected:
  CameraPublisherTest()
      : camera_participant_(on_test_domain("camera_publisher_test_camera")),
        reader_participant_(on_test_domain("camera_publisher_test_reader")),
        camera_(camera_participant_, "test", "camera_optical"),
        frames_(reader_participant_, "camera/test/frame", QosKind::kImageFrame,
                [this](const msg::ImageFrame& f, const SampleMeta&) {
                  SeenFrame s;
                  s.stamp_ns = f.stamp_ns();
                  s.seq = f.seq();
                  s.frame_id = c_string(f.frame_id().data(), f.frame_id().size());
                  s.encoding = c_string(f.encoding().data(), f.encoding().size());
                  s.width = f.width();
                  s.height = f.height();
                  s.step = f.step();
                  s.data.assign(f.data().data(), f.data().data() + f.data_size());
                  std::lock_guard lock(mutex_);
                  seen_frames_.push_back(std::move(s));
                }) {
    // A 7 x 3 mono8 image in rows of 8 bytes (one byte of padding each, copied verbatim).
    pixels_.resize(8 * 3);
    std::iota(pixels_.begin(), pixels_.end(), uint8_t{1});
  }

  PixelView view() const { return {pixels_.data(), pixels_.size(), 7, 3, 8, "mono8"}; }

  size_t frames_seen() {
    std::lock_guard lock(mutex_);
    return seen_frames_.size();
  }

  // Declared before the reader, whose handler uses them until it is destroyed.
  std::mutex mutex_;
  std::vector<SeenFrame> seen_frames_;
  std::vector<uint8_t> pixels_;
  Participant camera_participant_, reader_participant_;
  CameraPublisher camera_;
  Subscriber<msg::ImageFrame> frames_;
};

TEST_F(CameraPublisherTest, FramesCarryThePixelsAndTheCompactImageOnlyGoesToAListener) {
  EXPECT_EQ(camera_.topic("info"), "camera/test/info");
  ASSERT_TRUE(vigor::test::eventually([&] { return frames_.matched() > 0; }, 10s));

  camera_.publish(1'000, view());
  ASSERT_TRUE(vigor::test::eventually([&] { return frames_seen() == 1; }, 5s));
  {
    std::lock_guard lock(mutex_);
    const SeenFrame& f = seen_frames_[0];
    EXPECT_EQ(f.stamp_ns, 1'000);
    EXPECT_EQ(f.seq, 1u);
    EXPECT_EQ(f.frame_id, "camera_optical");
    EXPECT_EQ(f.encoding, "mono8");
    EXPECT_EQ(f.width, 7u);
    EXPECT_EQ(f.height, 3u);
    EXPECT_EQ(f.step, 8u);
    EXPECT_EQ(f.data, pixels_);
  }
  EXPECT_EQ(camera_.counters().images, 0u) << "no reader on camera/test/image";

  std::mutex image_mutex;
  std::optional<msg::Image> image;
  Subscriber<msg::Image> images(reader_participant_, "camera/test/image", QosKind::kImage,
                                [&](const msg::Image& m, const SampleMeta&) {
                                  std::lock_guard lock(image_mutex);
                                  image = m;
                                });
  ASSERT_TRUE(vigor::test::eventually([&] { return images.matched() > 0; }, 10s));
  // The writer learns of the reader a little after the reader of the writer.
  ASSERT_TRUE(vigor::test::eventually(
      [&] {
        camera_.publish(2'000, view());
        std::lock_guard lock(image_mutex);
        return image.has_value();
      },
      10s));
  std::lock_guard lock(image_mutex);
  EXPECT_EQ(image->header().frame_id().to_string(), "camera_optical");
  EXPECT_EQ(image->header().stamp_ns(), 2'000);
  EXPECT_GE(image->header().seq(), 2u);
  EXPECT_EQ(image->encoding().to_string(), "mono8");
  EXPECT_EQ(image->width(), 7u);
  EXPECT_EQ(image->height(), 3u);
  EXPECT_EQ(image->step(), 8u);
  EXPECT_EQ(image->data(), pixels_);
  const auto c = camera_.counters();
  EXPECT_GE(c.images, 1u);
  EXPECT_EQ(c.frames, c.published + c.dropped_no_loan);
}

TEST_F(CameraPublisherTest, AnOversizeFrameIsDroppedCountedAndLeavesAGap) {
  ASSERT_TRUE(vigor::test::eventually([&] { return frames_.matched() > 0; }, 10s));
  std::vector<uint8_t> huge(msg::IMAGE_FRAME_CAPACITY + 1, 0);
  camera_.publish(1'000, {huge.data(), huge.size(), 4096, 2449, 4096, "mono8"});
  camera_.publish(2'000, view());
  ASSERT_TRUE(vigor::test::eventually([&] { return frames_seen() == 1; }, 5s));
  {
    std::lock_guard lock(mutex_);
    EXPECT_EQ(seen_frames_[0].seq, 2u) << "the dropped frame is a gap in seq";
  }
  const auto c = camera_.counters();
  EXPECT_EQ(c.frames, 2u);
  EXPECT_EQ(c.published, 1u);
  EXPECT_EQ(c.dropped_oversize, 1u);
}

}  // namespace
