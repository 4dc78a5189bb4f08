// sim_camera in its own process, driven by a joint state publisher here: frames on both image
// topics with the right size, increasing stamps, the configured exposure-to-publish latency, and
// pixels equal to an in-process EyeInHandView render of the same joints.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <opencv2/core.hpp>
#include <thread>

#include "vigor/msg_convert/convert.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/sim_camera/eye_in_hand_view.hpp"
#include "vigor/test/test_env.hpp"

namespace {

using namespace std::chrono_literals;
using namespace vigor;
using vigor::test::eventually;

constexpr double kRateHz = 25;
constexpr double kLatencyMs = 60;
constexpr const char* kName = "sim_camera_under_test";

struct Received {
  int64_t stamp_ns = 0;
  uint64_t seq = 0;
  int64_t latency_ns = 0;
  int width = 0, height = 0;
  std::string encoding;
  cv::Mat image;  // a copy, kept for the first frames only
};

class Recorder {
 public:
  explicit Recorder(size_t keep_images) : keep_images_(keep_images) {}
  void add(Received r, const cv::Mat& view) {
    std::lock_guard lock(mutex_);
    if (frames_.size() < keep_images_) r.image = view.clone();
    frames_.push_back(std::move(r));
  }
  std::vector<Received> frames() const {
    std::lock_guard lock(mutex_);
    return frames_;
  }
  size_t size() const {
    std::lock_guard lock(mutex_);
    return frames_.size();
  }

 private:
  size_t keep_images_;
  mutable std::mutex mutex_;
  std::vector<Received> frames_;
};

struct HealthSeen {
  std::mutex mutex;
  std::optional<msg::Health> last;
  std::optional<msg::Health> get() {
    std::lock_guard lock(mutex);
    return last;
  }
};

double stat_of(const msg::Health& h, const std::string& key) {
  for (const auto& kv : h.stats()) {
    if (kv.key().to_string() == key) return kv.value();
  }
  return NAN;
}

kinematics::JointVector test_joints() {
  kinematics::JointVector q = kinematics::rx90_ready_joints();
  q(0) += 0.03;
  q(4) -= 0.05;
  q(5) += 0.2;
  return q;
}
constexpr double kTurntableAngle = 0.15;

msg::JointState joint_state(const kinematics::JointVector& q, double turntable) {
  msg::JointState m;
  m.header().stamp_ns(runtime::now_ns());
  m.header().frame_id("base");
  m.name({"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6", "turntable"});
  m.position({q(0), q(1), q(2), q(3), q(4), q(5), turntable});
  m.velocity(std::vector<double>(7, 0.0));
  return m;
}

// What the component is told, and the same configuration for the in-process reference view.
const std::vector<std::string> kSettings = {
    "camera_id=simtest",     "rate_hz=25",          "latency_ms=60",
    "render.noise_sigma=0",  "render.seed=7",       "render.clutter=true",
    "cell.turntable.present=true", "render.occlusion.fraction=0.1"};

sim_camera::EyeInHandView reference_view() {
  sim_camera::CellViewConfig c;
  runtime::Parameters p("reference");
  c.declare(p);
  for (const auto& s : kSettings) {
    if (s.rfind("camera_id", 0) == 0 || s.rfind("rate_hz", 0) == 0 || s.rfind("latency_ms", 0) == 0)
      continue;
    p.set_override(s);
  }
  return sim_camera::EyeInHandView::from_config(c);
}

class SimCameraProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    std::vector<std::string> argv = {test::bin("sim_camera"), "--name", kName, "--domain",
                                     std::to_string(test::domain_id())};
    for (const auto& s : kSettings) {
      argv.push_back("--set");
      argv.push_back(s);
    }
    child_ = std::make_unique<runtime::ChildProcess>(runtime::ProcessSpec{argv, {}, {}, {}});
    participant_ = std::make_unique<runtime::Participant>(
        runtime::ParticipantOptions{"sim_camera_test", test::domain_id(), "", "vigor_participant"});
  }
  void TearDown() override {
    participant_.reset();
    if (child_) {
      const auto status = child_->stop();
      EXPECT_TRUE(status.success()) << "sim_camera: " << status.describe();
    }
  }

  std::unique_ptr<runtime::ChildProcess> child_;
  std::unique_ptr<runtime::Participant> participant_;
};

TEST_F(SimCameraProcess, PublishesTheViewOfTheJointsWithItsLatency) {
  HealthSeen health;
  runtime::Subscriber<msg::Health> health_sub(
      *participant_, "health", runtime::QosKind::kLatched,
      [&](const msg::Health& h, const runtime::SampleMeta&) {
        if (h.name().to_string() != kName) return;
        std::lock_guard lock(health.mutex);
        health.last = h;
      });
  Recorder frames(8), images(4);
  runtime::Subscriber<msg::ImageFrame> frame_sub(
      *participant_, "camera/simtest/frame", runtime::QosKind::kImageFrame,
      [&](const msg::ImageFrame& m, const runtime::SampleMeta&) {
        const int64_t now = runtime::now_ns();
        Received r;
        r.stamp_ns = m.stamp_ns();
        r.seq = m.seq();
        r.latency_ns = now - m.stamp_ns();
        r.width = static_cast<int>(m.width());
        r.height = static_cast<int>(m.height());
        r.encoding = std::string(m.encoding().data(), strnlen(m.encoding().data(), m.encoding().size()));
        frames.add(std::move(r), msg_convert::view_of(m));
      });
  runtime::Subscriber<msg::Image> image_sub(
      *participant_, "camera/simtest/image", runtime::QosKind::kImage,
      [&](const msg::Image& m, const runtime::SampleMeta&) {
        const int64_t now = runtime::now_ns();
        Received r;
        r.stamp_ns = m.header().stamp_ns();
        r.seq = m.header().seq();
        r.latency_ns = now - m.header().stamp_ns();
        r.width = static_cast<int>(m.width());
        r.height = static_cast<int>(m.height());
        r.encoding = m.encoding().to_string();
        images.add(std::move(r), msg_convert::view_of(m));
      });
  std::mutex info_mutex;
  std::optional<msg::CameraInfo> info;
  runtime::Subscriber<msg::CameraInfo> info_sub(
      *participant_, "camera/simtest/info", runtime::QosKind::kLatched,
      [&](const msg::CameraInfo& m, const runtime::SampleMeta&) {
        std::lock_guard lock(info_mutex);
        info = m;
      });

  // Before any joint state: a warning, and no image.
  ASSERT_TRUE(eventually([&] { return health.get().has_value(); }, 30s)) << "no health from sim_camera";
  EXPECT_EQ(health.get()->severity(), msg::HEALTH_WARNING);
  EXPECT_EQ(health.get()->message().to_string(), "waiting for robot/joint_state");
  ASSERT_TRUE(eventually([&] { return frame_sub.matched() > 0 && image_sub.matched() > 0; }, 20s));
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(frames.size(), 0u) << "frames without a joint state";
  EXPECT_EQ(images.size(), 0u);

  ASSERT_TRUE(eventually(
      [&] {
        std::lock_guard lock(info_mutex);
        return info.has_value();
      },
      10s));
  {
    std::lock_guard lock(info_mutex);
    EXPECT_EQ(info->width(), 640u);
    EXPECT_EQ(info->height(), 480u);
    EXPECT_DOUBLE_EQ(info->k()[0], 800.0);
    EXPECT_EQ(info->header().frame_id().to_string(), "camera");
  }

  // Joint states at 50 Hz, as the gateway would (much slower than its 250 Hz, enough here).
  const kinematics::JointVector q = test_joints();
  std::atomic<bool> stop{false};
  runtime::Publisher<msg::JointState> joints_pub(*participant_, "robot/joint_state",
                                                 runtime::QosKind::kState);
  std::thread joint_thread([&] {
    while (!stop) {
      joints_pub.publish(joint_state(q, kTurntableAngle));
      std::this_thread::sleep_for(20ms);
    }
  });
  const bool enough = eventually([&] { return frames.size() >= 40 && images.size() >= 20; }, 60s);
  // Health: OK while the joints flow, with its figures.
  const bool healthy = eventually(
      [&] {
        auto h = health.get();
        return h && h->severity() == msg::HEALTH_OK && stat_of(*h, "fps") > 0 &&
               stat_of(*h, "render_ms") > 0;
      },
      10s);
  stop = true;
  joint_thread.join();
  ASSERT_TRUE(enough) << frames.size() << " frames, " << images.size() << " images";
  EXPECT_TRUE(healthy) << "health: " << (health.get() ? health.get()->message().to_string() : "none");
  EXPECT_GT(stat_of(*health.get(), "published"), 0.0);

  const double period_ns = 1e9 / kRateHz;
  for (const Recorder* recorder : {&frames, &images}) {
    const auto received = recorder->frames();
    for (size_t i = 0; i < received.size(); ++i) {
      const auto& r = received[i];
      SCOPED_TRACE("frame " + std::to_string(i) + " seq " + std::to_string(r.seq));
      EXPECT_EQ(r.width, 640);
      EXPECT_EQ(r.height, 480);
      EXPECT_EQ(r.encoding, "mono8");
      EXPECT_GE(r.latency_ns, static_cast<int64_t>(kLatencyMs * 1e6));
      EXPECT_LT(r.latency_ns, static_cast<int64_t>(kLatencyMs * 1e6 + 3 * period_ns));
      if (i > 0) {
        EXPECT_GT(r.stamp_ns, received[i - 1].stamp_ns);
        EXPECT_GT(r.seq, received[i - 1].seq);
      }
    }
  }

  {
    std::vector<int64_t> latencies;
    for (const auto& r : frames.frames()) latencies.push_back(r.latency_ns);
    std::sort(latencies.begin(), latencies.end());
    std::printf("frame latency (latency_ms %.0f, %.0f Hz): min %.2f ms, median %.2f ms, max %.2f ms\n",
                kLatencyMs, kRateHz, latencies.front() / 1e6, latencies[latencies.size() / 2] / 1e6,
                latencies.back() / 1e6);
  }

  // Pixels: what the same view renders here from the same joints.
  sim_camera::EyeInHandView view = reference_view();
  const cv::Mat expected = view.render(q, kTurntableAngle);
  int compared = 0;
  for (const Recorder* recorder : {&frames, &images}) {
    for (const auto& r : recorder->frames()) {
      if (r.image.empty()) continue;
      ASSERT_EQ(r.image.size(), expected.size());
      EXPECT_LE(cv::norm(r.image, expected, cv::NORM_INF), 1.0) << "seq " << r.seq;
      ++compared;
    }
  }
  EXPECT_GE(compared, 12);
  // The view is not trivially uniform: the part is in it.
  double lo = 0, hi = 0;
  cv::minMaxLoc(expected, &lo, &hi);
  EXPECT_GT(hi - lo, 50);
}

}  // namespace
