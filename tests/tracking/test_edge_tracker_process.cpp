// edge_tracker in its own process (issue 3, items 5 and 8): a malformed model file is refused at
// start with its file and line; the initial pose comes from a TrackedPose topic (a non-finite
// one is refused); blank and wrong-size images give LOST with a reason and a finite pose.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include "vigor/msg_convert/convert.hpp"
#include "vigor/geometry/se3.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/test/test_env.hpp"

namespace {

using namespace std::chrono_literals;
using namespace vigor;
using vigor::test::eventually;

std::string camera_info_file() { return test::source_dir() + "/deploy/config/eye_camera.yaml"; }

// Collects a child's output lines.
struct Output {
  std::mutex mutex;
  std::string text;
  std::function<void(const std::string&)> sink() {
    return [this](const std::string& line) {
      std::lock_guard lock(mutex);
      text += line + "\n";
    };
  }
  std::string get() {
    std::lock_guard lock(mutex);
    return text;
  }
};

TEST(EdgeTrackerProcess, MalformedModelFileIsRefusedAtStartWithItsFileAndLine) {
  const std::filesystem::path model =
      std::filesystem::temp_directory_path() /
      ("edge_tracker_bad_model_" + std::to_string(test::domain_id()) + ".obj");
  {
    std::ofstream out(model);
    out << "# a triangle whose third vertex is not a number\nv 0 0 0\nv 1 0 0\nv nan 1 0\n"
           "f 1 2 3\n";
  }
  Output output;
  runtime::ChildProcess child(runtime::ProcessSpec{
      {test::bin("edge_tracker"), "--domain", std::to_string(test::domain_id()), "--set",
       "model_file=" + model.string(), "--set", "camera_info_file=" + camera_info_file()},
      {},
      output.sink(),
      {}});
  const auto status = child.wait_for(30s);
  std::filesystem::remove(model);
  ASSERT_TRUE(status.has_value()) << "edge_tracker kept running on a malformed model";
  EXPECT_TRUE(status->exited && status->code != 0) << status->describe();
  EXPECT_NE(output.get().find(model.string() + ":4:"), std::string::npos) << output.get();
}

class PoseLog {
 public:
  void add(const msg::TrackedPose& m) {
    std::lock_guard lock(mutex_);
    last_ = m;
    ++count_;
  }
  std::optional<msg::TrackedPose> last() {
    std::lock_guard lock(mutex_);
    return last_;
  }
  int count() {
    std::lock_guard lock(mutex_);
    return count_;
  }

 private:
  std::mutex mutex_;
  std::optional<msg::TrackedPose> last_;
  int count_ = 0;
};

msg::Image grey_image(int width, int height, int grey, uint64_t seq) {
  msg::Image m;
  msg_convert::fill_image(m, cv::Mat(height, width, CV_8UC1, cv::Scalar(grey)), "mono8");
  m.header().seq(seq);
  m.header().stamp_ns(static_cast<int64_t>(seq) * 40'000'000);
  return m;
}

TEST(EdgeTrackerProcess, TakesItsInitialPoseFromATopicAndReportsBadImagesAsLost) {
  Output output;
  runtime::ChildProcess child(runtime::ProcessSpec{
      {test::bin("edge_tracker"), "--domain", std::to_string(test::domain_id()), "--set",
       "model_file=" + test::source_dir() + "/deploy/models/ship_part.obj", "--set",
       "camera_info_file=" + camera_info_file(), "--set", "camera_id=trktest", "--set",
       "image_source=image", "--set", "init_pose_topic=test/init_pose"},
      {},
      output.sink(),
      {}});
  runtime::Participant participant(runtime::ParticipantOptions{
      "edge_tracker_process_test", test::domain_id(), "", "vigor_participant"});
  runtime::Publisher<msg::Image> images(participant, "camera/trktest/image",
                                        runtime::QosKind::kImage);
  runtime::Publisher<msg::TrackedPose> init(participant, "test/init_pose",
                                            runtime::QosKind::kState);
  PoseLog poses;
  runtime::Subscriber<msg::TrackedPose> pose_sub(
      participant, "tracker/pose", runtime::QosKind::kState,
      [&](const msg::TrackedPose& m, const runtime::SampleMeta&) { poses.add(m); });
  ASSERT_TRUE(eventually([&] { return images.matched() > 0 && init.matched() > 0; }, 30s))
      << "edge_tracker did not subscribe\n"
      << output.get();
  ASSERT_TRUE(eventually([&] { return pose_sub.matched() > 0; }, 10s));

  uint64_t seq = 0;
  // Publishes `image` until a pose computed from it comes back; returns that pose.
  auto track = [&](const msg::Image& image) -> std::optional<msg::TrackedPose> {
    std::optional<msg::TrackedPose> seen;
    eventually(
        [&] {
          images.publish(image);
          std::this_thread::sleep_for(50ms);
          seen = poses.last();
          return seen && seen->image_seq() == image.header().seq();
        },
        10s);
    if (!seen || seen->image_seq() != image.header().seq()) return std::nullopt;
    return seen;
  };

  // No pose yet.
  auto r = track(grey_image(640, 480, 90, ++seq));
  ASSERT_TRUE(r) << output.get();
  EXPECT_EQ(r->status(), msg::TRACKING_INITIALISING);
  EXPECT_EQ(r->reason().to_string(), "no initial pose");

  // A non-finite pose on the topic is refused.
  msg::TrackedPose bad;
  msg_convert::set_pose(bad, Eigen::Isometry3d::Identity());
  bad.translation()[2] = std::nan("");
  bad.status(msg::TRACKING_OK);
  init.publish(bad);
  std::this_thread::sleep_for(300ms);
  r = track(grey_image(640, 480, 90, ++seq));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->reason().to_string(), "no initial pose");

  // A good one initialises the tracker; a blank image then is LOST, at that (finite) pose.
  const Eigen::Isometry3d given =
      geometry::from_translation_rotvec({0.004, -0.003, 0.365}, {0.0156, 3.1163, -0.039});
  msg::TrackedPose good;
  msg_convert::set_pose(good, given);
  good.status(msg::TRACKING_OK);
  init.publish(good);
  ASSERT_TRUE(eventually(
      [&] { return output.get().find("initialised from test/init_pose") != std::string::npos; },
      10s))
      << output.get();
  r = track(grey_image(640, 480, 90, ++seq));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status(), msg::TRACKING_LOST);
  EXPECT_FALSE(r->reason().to_string().empty());
  const auto published = msg_convert::pose_of(*r);
  ASSERT_TRUE(published.has_value());
  EXPECT_LT((published->translation() - given.translation()).norm(), 1e-9);

  // An image of the wrong size: LOST, and the reason says so.
  r = track(grey_image(320, 240, 90, ++seq));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status(), msg::TRACKING_LOST);
  EXPECT_NE(r->reason().to_string().find("320x240"), std::string::npos) << r->reason();
  EXPECT_TRUE(msg_convert::pose_of(*r).has_value());  // finite

  const auto status = child.stop();
  EXPECT_TRUE(status.success()) << status.describe() << "\n" << output.get();
}

}  // namespace
