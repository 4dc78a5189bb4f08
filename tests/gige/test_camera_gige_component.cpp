// The camera_gige component in its own process against Aravis' stock fake camera
// (arv-fake-gv-camera-0.8): ImageFrame samples on DDS with the stock pattern intact, the compact
// stream while someone listens, CameraInfo from the YAML, capture statistics in its Health,
// WARNING while the camera is lost and streaming again when it is back, a stalled reader that
// never slows the camera, and clear errors with a non-zero exit.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>
#include <unistd.h>
#include <vigor/gige_sim/test_pattern.hpp>

#include "fake_camera_process.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/test_env.hpp"

namespace {

using namespace std::chrono_literals;
using namespace vigor;
using vigor::camera_gige::testing::fake_camera;
using vigor::camera_gige::testing::FakeCameraProcess;
using vigor::test::eventually;

constexpr const char* kName = "camera_gige_under_test";

struct FrameRecord {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;
  int64_t latency_ns = 0;
  int width = 0, height = 0;
  std::string encoding;
  std::optional<int> shift;  // the ramp's shift, nullopt if the pattern is broken
  std::string problem;
};

std::string encoding_of(const msg::ImageFrame& m) {
  return std::string(m.encoding().data(), strnlen(m.encoding().data(), m.encoding().size()));
}

class Frames {
 public:
  void add(FrameRecord r) {
    std::lock_guard lock(mutex_);
    records_.push_back(std::move(r));
  }
  std::vector<FrameRecord> get() const {
    std::lock_guard lock(mutex_);
    return records_;
  }
  size_t size() const {
    std::lock_guard lock(mutex_);
    return records_.size();
  }

 private:
  mutable std::mutex mutex_;
  std::vector<FrameRecord> records_;
};

FrameRecord record_of(uint64_t seq, int64_t stamp, int width, int height, uint32_t step,
                      const std::string& encoding, const uint8_t* data) {
  FrameRecord r;
  r.seq = seq;
  r.stamp_ns = stamp;
  r.latency_ns = runtime::now_ns() - stamp;
  r.width = width;
  r.height = height;
  r.encoding = encoding;
  r.shift = gige_sim::match_diagonal_ramp(data, width, height, step, &r.problem);
  return r;
}

struct HealthSeen {
  mutable std::mutex mutex;
  std::optional<msg::Health> last;
  std::optional<msg::Health> get() const {
    std::lock_guard lock(mutex);
    return last;
  }
  double stat(const std::string& key) const {
    const auto h = get();
    if (!h) return NAN;
    for (const auto& kv : h->stats()) {
      if (kv.key().to_string() == key) return kv.value();
    }
    return NAN;
  }
  bool is(msg::Severity s) const {
    const auto h = get();
    return h && h->severity() == s;
  }
  std::string message() const {
    const auto h = get();
    return h ? h->message().to_string() : "(none)";
  }
};

std::string write_camera_info(int width, int height) {
  const std::string path = ::testing::TempDir() + "camera_gige_test_" + std::to_string(getpid()) + ".yaml";
  std::ofstream out(path);
  out << "image_width: " << width << "\nimage_height: " << height << "\ncamera_name: fake\n"
      << "camera_matrix: {rows: 3, cols: 3, data: [600, 0, 255.5, 0, 600, 255.5, 0, 0, 1]}\n"
      << "distortion_model: plumb_bob\n"
      << "distortion_coefficients: {rows: 1, cols: 5, data: [0.01, 0, 0, 0, 0]}\n"
      << "rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n"
      << "projection_matrix: {rows: 3, cols: 4, data: [600, 0, 255.5, 0, 0, 600, 255.5, 0, 0, 0, 1, 0]}\n";
  return path;
}

struct Child {
  std::unique_ptr<runtime::ChildProcess> process;
  std::shared_ptr<std::mutex> mutex = std::make_shared<std::mutex>();
  std::shared_ptr<std::string> output = std::make_shared<std::string>();
  std::string text() const {
    std::lock_guard lock(*mutex);
    return *output;
  }
};

Child start_camera_gige(const std::vector<std::string>& settings) {
  std::vector<std::string> argv = {test::bin("camera_gige"), "--name", kName, "--domain",
                                   std::to_string(test::domain_id())};
  for (const auto& s : settings) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  Child c;
  runtime::ProcessSpec spec;
  spec.argv = argv;
  spec.on_line = [m = c.mutex, o = c.output](const std::string& line) {
    std::lock_guard lock(*m);
    *o += line + "\n";
    std::fprintf(stderr, "[camera_gige] %s\n", line.c_str());
  };
  c.process = std::make_unique<runtime::ChildProcess>(spec);
  return c;
}

class CameraGigeComponent : public ::testing::Test {
 protected:
  void SetUp() override {
    participant_ = std::make_unique<runtime::Participant>(runtime::ParticipantOptions{
        "camera_gige_test", test::domain_id(), "", "vigor_participant"});
    health_sub_ = std::make_unique<runtime::Subscriber<msg::Health>>(
        *participant_, "health", runtime::QosKind::kLatched,
        [this](const msg::Health& h, const runtime::SampleMeta&) {
          if (h.name().to_string() != kName) return;
          std::lock_guard lock(health_.mutex);
          health_.last = h;
        });
  }
  void TearDown() override {
    health_sub_.reset();
    participant_.reset();
  }

  static std::vector<std::string> settings() {
    return {"device=127.0.0.1", "camera_id=gigetest", "capture.frame_timeout_s=1",
            "capture.reconnect_interval_s=0.3"};
  }

  std::unique_ptr<runtime::Participant> participant_;
  HealthSeen health_;
  std::unique_ptr<runtime::Subscriber<msg::Health>> health_sub_;
};

TEST_F(CameraGigeComponent, PublishesTheStockPatternOnBothTopicsWithItsStatistics) {
  FakeCameraProcess fake(fake_camera("VIGORDDS"));
  const std::string info_file = write_camera_info(512, 512);
  auto settings = CameraGigeComponent::settings();
  settings.push_back("camera_info_file=" + info_file);
  Child child = start_camera_gige(settings);

  Frames frames, images;
  runtime::Subscriber<msg::ImageFrame> frame_sub(
      *participant_, "camera/gigetest/frame", runtime::QosKind::kImageFrame,
      [&](const msg::ImageFrame& m, const runtime::SampleMeta&) {
        frames.add(record_of(m.seq(), m.stamp_ns(), static_cast<int>(m.width()),
                             static_cast<int>(m.height()), m.step(), encoding_of(m),
                             m.data().data()));
      });
  std::mutex info_mutex;
  std::optional<msg::CameraInfo> info;
  runtime::Subscriber<msg::CameraInfo> info_sub(
      *participant_, "camera/gigetest/info", runtime::QosKind::kLatched,
      [&](const msg::CameraInfo& m, const runtime::SampleMeta&) {
        std::lock_guard lock(info_mutex);
        info = m;
      });

  ASSERT_TRUE(eventually([&] { return frames.size() >= 30; }, 40s))
      << frames.size() << " frames; output:\n" << child.text();
  // Nobody listened to the compact stream so far; now someone does.
  {
    runtime::Subscriber<msg::Image> image_sub(
        *participant_, "camera/gigetest/image", runtime::QosKind::kImage,
        [&](const msg::Image& m, const runtime::SampleMeta&) {
          images.add(record_of(m.header().seq(), m.header().stamp_ns(),
                               static_cast<int>(m.width()), static_cast<int>(m.height()), m.step(),
                               m.encoding().to_string(), m.data().data()));
        });
    ASSERT_TRUE(eventually([&] { return images.size() >= 10; }, 20s)) << images.size() << " images";
  }

  const auto received = frames.get();
  for (const auto* list : {&received}) {
    for (size_t i = 0; i < list->size(); ++i) {
      const auto& r = (*list)[i];
      SCOPED_TRACE("frame seq " + std::to_string(r.seq));
      EXPECT_EQ(r.width, 512);
      EXPECT_EQ(r.height, 512);
      EXPECT_EQ(r.encoding, "mono8");
      ASSERT_TRUE(r.shift) << r.problem;
      // Exposure (camera time mapped to host) precedes delivery, by less than a second.
      EXPECT_GT(r.latency_ns, 0);
      EXPECT_LT(r.latency_ns, 1'000'000'000);
      if (i > 0) {
        const auto& p = (*list)[i - 1];
        EXPECT_GT(r.seq, p.seq);
        EXPECT_GT(r.stamp_ns, p.stamp_ns);
        // The ramp moves one grey level per camera frame: as many as the sequence advanced.
        EXPECT_EQ((*r.shift - *p.shift + 255) % 255, static_cast<int>((r.seq - p.seq) % 255));
      }
    }
  }
  for (const auto& r : images.get()) {
    EXPECT_EQ(r.width, 512);
    EXPECT_EQ(r.encoding, "mono8");
    EXPECT_TRUE(r.shift) << "compact image seq " << r.seq << ": " << r.problem;
  }
  {
    std::lock_guard lock(info_mutex);
    ASSERT_TRUE(info.has_value()) << "no camera info";
    EXPECT_EQ(info->width(), 512u);
    EXPECT_DOUBLE_EQ(info->k()[0], 600.0);
    EXPECT_DOUBLE_EQ(info->d()[0], 0.01);
  }

  ASSERT_TRUE(eventually([&] { return health_.stat("completed") >= 30; }, 10s)) << health_.message();
  EXPECT_TRUE(health_.is(msg::HEALTH_OK)) << health_.message();
  EXPECT_GT(health_.stat("fps"), 0.0);
  EXPECT_EQ(health_.stat("failed"), 0.0);
  EXPECT_EQ(health_.stat("reconnects"), 0.0);
  EXPECT_GE(health_.stat("underruns"), 0.0);
  EXPECT_GE(health_.stat("resent"), 0.0);
  EXPECT_GE(health_.stat("published"), static_cast<double>(received.size()));
  EXPECT_EQ(health_.stat("connected"), 1.0);

  const auto status = child.process->stop();
  EXPECT_TRUE(status.success()) << status.describe();
  std::remove(info_file.c_str());
}

TEST_F(CameraGigeComponent, WarnsWhileTheCameraIsLostAndStreamsAgainWhenItIsBack) {
  auto fake = std::make_unique<FakeCameraProcess>(fake_camera("VIGORDDS"));
  Child child = start_camera_gige(settings());
  Frames frames;
  runtime::Subscriber<msg::ImageFrame> frame_sub(
      *participant_, "camera/gigetest/frame", runtime::QosKind::kImageFrame,
      [&](const msg::ImageFrame& m, const runtime::SampleMeta&) {
        frames.add(record_of(m.seq(), m.stamp_ns(), static_cast<int>(m.width()),
                             static_cast<int>(m.height()), m.step(), encoding_of(m),
                             m.data().data()));
      });
  ASSERT_TRUE(eventually([&] { return frames.size() >= 10; }, 40s)) << child.text();

  fake->kill();
  ASSERT_TRUE(eventually([&] { return health_.is(msg::HEALTH_WARNING); }, 15s))
      << "no warning after the camera died: " << health_.message();
  EXPECT_NE(health_.message().find("camera lost"), std::string::npos) << health_.message();
  EXPECT_EQ(health_.stat("connected"), 0.0);
  // Still lost a second later (the heartbeat repeats it).
  std::this_thread::sleep_for(1500ms);
  EXPECT_TRUE(health_.is(msg::HEALTH_WARNING)) << health_.message();

  const size_t before = frames.size();
  fake = std::make_unique<FakeCameraProcess>(fake_camera("VIGORDDS"));
  ASSERT_TRUE(eventually([&] { return frames.size() >= before + 10; }, 30s))
      << "no frames after the camera came back; output:\n" << child.text();
  ASSERT_TRUE(eventually([&] { return health_.is(msg::HEALTH_OK); }, 5s)) << health_.message();
  EXPECT_TRUE(eventually([&] { return health_.stat("reconnects") >= 1.0; }, 5s));
  for (const auto& r : frames.get()) EXPECT_TRUE(r.shift) << "seq " << r.seq << ": " << r.problem;

  const auto status = child.process->stop();
  EXPECT_TRUE(status.success()) << status.describe();
}

TEST_F(CameraGigeComponent, AStalledReaderNeverSlowsTheCamera) {
  FakeCameraProcess fake(fake_camera("VIGORDDS"));
  Child child = start_camera_gige(settings());
  std::atomic<int> taken{0};
  std::atomic<bool> stall{true};
  // Holds every frame it is given for 300 ms: without the drop rule the camera would wait.
  runtime::Subscriber<msg::ImageFrame> slow_sub(
      *participant_, "camera/gigetest/frame", runtime::QosKind::kImageFrame,
      [&](const msg::ImageFrame&, const runtime::SampleMeta&) {
        ++taken;
        if (stall) std::this_thread::sleep_for(300ms);
      });
  ASSERT_TRUE(eventually([&] { return taken.load() >= 2; }, 40s)) << child.text();
  ASSERT_TRUE(eventually([&] { return health_.stat("completed") > 0; }, 10s));
  const double completed0 = health_.stat("completed");
  const double published0 = health_.stat("published");
  std::this_thread::sleep_for(3s);
  const double completed1 = health_.stat("completed");
  const double published1 = health_.stat("published") + health_.stat("dropped_no_loan");
  stall = false;
  // The reader took about 3 s / 300 ms = 10 frames; the camera went on at its own rate.
  EXPECT_LT(taken.load(), 20);
  EXPECT_GT(completed1 - completed0, 2.0 * (taken.load()));
  EXPECT_NEAR(published1 - published0, completed1 - completed0, 10.0);
  // Aravis underruns come from CPU starvation of the capture thread (a loaded CI host), not from
  // the stalled reader; a blocked camera would show in every frame, so a few are tolerated.
  EXPECT_LE(health_.stat("underruns"), 0.1 * (completed1 - completed0));
  std::printf("stalled reader: took %d frames while the camera completed %.0f\n", taken.load(),
              completed1 - completed0);
  const auto status = child.process->stop();
  EXPECT_TRUE(status.success()) << status.describe();
}

TEST_F(CameraGigeComponent, UnknownDeviceAndUnknownFeatureAreClearErrors) {
  {
    Child child = start_camera_gige({"device=no-such-camera-7", "open_timeout_s=0"});
    const auto status = child.process->wait_for(30s);
    ASSERT_TRUE(status.has_value()) << "camera_gige kept running without its camera";
    EXPECT_TRUE(status->exited);
    EXPECT_NE(status->code, 0);
    EXPECT_NE(child.text().find("no-such-camera-7"), std::string::npos) << child.text();
  }
  FakeCameraProcess fake(fake_camera("VIGORDDS"));
  {
    Child child = start_camera_gige({"device=127.0.0.1", "features=NoSuchFeature=3"});
    const auto status = child.process->wait_for(30s);
    ASSERT_TRUE(status.has_value()) << "camera_gige accepted an unknown feature";
    EXPECT_TRUE(status->exited);
    EXPECT_NE(status->code, 0);
    EXPECT_NE(child.text().find("'NoSuchFeature' = '3'"), std::string::npos) << child.text();
  }
}

}  // namespace
