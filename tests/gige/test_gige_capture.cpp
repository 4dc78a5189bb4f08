// camera_gige against Aravis' stock fake camera (arv-fake-gv-camera-0.8) as the protocol peer.

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <thread>
#include <tuple>
#include <vigor/camera_gige/gige_camera.hpp>
#include <vigor/gige_sim/test_pattern.hpp>

#include "fake_camera_process.hpp"
#include "frame_collector.hpp"

namespace {

using namespace std::chrono_literals;
using vigor::camera_gige::CameraConfig;
using vigor::camera_gige::FrameView;
using vigor::camera_gige::GigeCamera;
using vigor::camera_gige::testing::fake_camera;
using vigor::camera_gige::testing::FakeCameraProcess;
using vigor::camera_gige::testing::FrameCollector;

CameraConfig config_for(const std::string& device) {
  CameraConfig c;
  c.device = device;
  c.frame_timeout_s = 1.0;
  c.reconnect_interval_s = 0.3;
  return c;
}

// The stock camera's ramp, and its shift is the frame's own id: a frame is whole and is the one
// its id says, not a buffer left over from another frame.
std::string check_stock_pattern(const FrameView& frame) {
  if (frame.encoding != "mono8") return "encoding " + std::string(frame.encoding);
  std::string why;
  const auto shift = vigor::gige_sim::match_diagonal_ramp(frame.data, frame.width, frame.height,
                                                          frame.stride, &why);
  if (!shift) return why;
  if (static_cast<std::uint64_t>(*shift) != frame.frame_id % 255) {
    return "ramp shift " + std::to_string(*shift) + " but frame id " +
           std::to_string(frame.frame_id) + " (mod 255 = " + std::to_string(frame.frame_id % 255) +
           ")";
  }
  return "";
}

bool wait_until(const std::function<bool()>& condition, std::chrono::duration<double> timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return condition();
}

TEST(GigeCapture, DeliversTheStockTestPatternFrameByFrame) {
  FakeCameraProcess fake(fake_camera("VIGORCAP"));
  GigeCamera camera(config_for(FakeCameraProcess::kAddress));
  EXPECT_EQ(camera.device_info().serial, "VIGORCAP");
  EXPECT_GT(camera.packet_size(), 0);

  FrameCollector frames(check_stock_pattern);
  camera.start(frames.callback());
  ASSERT_TRUE(frames.wait_for(30, 20s)) << "only " << frames.size() << " frames";
  camera.stop();

  const auto records = frames.records();
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    EXPECT_EQ(r.problem, "") << "frame " << r.frame_id;
    EXPECT_GT(r.width, 0);
    EXPECT_GT(r.height, 0);
    // Host time of the exposure precedes its arrival, by less than a frame period.
    EXPECT_LE(r.host_timestamp_ns, r.receive_timestamp_ns);
    EXPECT_LT(r.receive_timestamp_ns - r.host_timestamp_ns, 1'000'000'000);
    if (i > 0) {
      EXPECT_GT(r.frame_id, records[i - 1].frame_id);
    }
  }
  const auto stats = camera.statistics();
  EXPECT_GE(stats.completed, records.size());
  EXPECT_EQ(stats.failed, 0u);
  EXPECT_EQ(stats.rejected, 0u);
  EXPECT_EQ(stats.delivered, records.size());
}

TEST(GigeCapture, OpensBySerialNumberAndByAravisId) {
  FakeCameraProcess fake(fake_camera("VIGORSN"));
  for (const std::string device : {"VIGORSN", "Aravis-Fake-VIGORSN"}) {
    GigeCamera camera(config_for(device));
    EXPECT_EQ(camera.device_info().serial, "VIGORSN") << device;
    EXPECT_EQ(camera.device_info().address, FakeCameraProcess::kAddress) << device;
    FrameCollector frames(check_stock_pattern);
    camera.start(frames.callback());
    EXPECT_TRUE(frames.wait_for(3, 10s)) << device;
  }
}

struct LossCase {
  double per_thousand;
  int height;  // smaller frames at higher loss, so that some still arrive whole
};

void PrintTo(const LossCase& c, std::ostream* os) {
  *os << c.per_thousand << " per thousand lost, 512x" << c.height;
}

class GigeCaptureLossy : public ::testing::TestWithParam<LossCase> {};

TEST_P(GigeCaptureLossy, DeliversCompleteFramesOnlyAndCountsTheRest) {
  const auto loss = GetParam();
  FakeCameraProcess fake(fake_camera("VIGORLOSS", loss.per_thousand));
  CameraConfig config = config_for(FakeCameraProcess::kAddress);
  config.width = 512;
  config.height = loss.height;
  config.packet_size = 4000;  // fixed, so that the number of packets per frame is known
  config.frame_rate_hz = 50;
  GigeCamera camera(config);

  FrameCollector frames(check_stock_pattern);
  camera.start(frames.callback());
  // Enough frames that both outcomes occur: P(frame whole) = (1 - loss)^packets.
  ASSERT_TRUE(wait_until(
      [&] {
        const auto s = camera.statistics();
        return s.delivered >= 10 && s.failed >= 5;
      },
      60s))
      << "delivered " << camera.statistics().delivered << ", failed " << camera.statistics().failed;
  camera.stop();

  for (const auto& r : frames.records()) {
    EXPECT_EQ(r.problem, "") << "corrupt frame " << r.frame_id << " delivered";
  }
  const auto stats = camera.statistics();
  EXPECT_EQ(stats.delivered, frames.size());
  EXPECT_GE(stats.completed, stats.delivered);
  EXPECT_GT(stats.missing_packets, 0u);
  EXPECT_EQ(stats.rejected, 0u);
  std::printf(
      "loss %.0f per thousand, %dx512 frames: delivered %llu, failed %llu, missing packets "
      "%llu\n",
      loss.per_thousand, loss.height, static_cast<unsigned long long>(stats.delivered),
      static_cast<unsigned long long>(stats.failed),
      static_cast<unsigned long long>(stats.missing_packets));
}

INSTANTIATE_TEST_SUITE_P(PacketLoss, GigeCaptureLossy,
                         ::testing::Values(LossCase{10, 512}, LossCase{100, 64}),
                         [](const auto& info) {
                           return "per_thousand_" +
                                  std::to_string(static_cast<int>(info.param.per_thousand));
                         });

// Opened by serial number (found again by discovery) and by address (reached directly).
class GigeCaptureReconnect : public ::testing::TestWithParam<std::string> {};

TEST_P(GigeCaptureReconnect, ResumesWhenTheCameraComesBackWithoutARestart) {
  // Each failed reopen attempt in the log, to see where the time goes if this fails.
  spdlog::set_level(spdlog::level::debug);
  auto fake = std::make_unique<FakeCameraProcess>(fake_camera("VIGORBACK"));
  GigeCamera camera(config_for(GetParam()));

  std::atomic<int> lost{0}, back{0};
  FrameCollector frames(check_stock_pattern);
  camera.start(frames.callback(),
               [&](bool connected, const std::string&) { (connected ? back : lost)++; });
  ASSERT_TRUE(frames.wait_for(10, 20s));

  fake->kill();
  ASSERT_TRUE(wait_until([&] { return !camera.statistics().connected; }, 15s))
      << "the loss of the camera was not noticed";
  EXPECT_EQ(lost.load(), 1);
  const std::size_t before = frames.size();
  std::this_thread::sleep_for(1s);  // a few failed reopen attempts
  EXPECT_EQ(frames.size(), before);

  fake = std::make_unique<FakeCameraProcess>(fake_camera("VIGORBACK"));
  ASSERT_TRUE(frames.wait_for(before + 10, 30s))
      << "capture did not resume: " << frames.size() - before << " frames after the restart";
  const auto stats = camera.statistics();
  EXPECT_TRUE(stats.connected);
  EXPECT_EQ(stats.reconnects, 1u);
  EXPECT_EQ(back.load(), 1);
  camera.stop();
  for (const auto& r : frames.records()) EXPECT_EQ(r.problem, "") << "frame " << r.frame_id;
  spdlog::set_level(spdlog::level::info);
}

INSTANTIATE_TEST_SUITE_P(ByDevice, GigeCaptureReconnect,
                         ::testing::Values("VIGORBACK", "127.0.0.1"), [](const auto& info) {
                           return info.param == "VIGORBACK" ? std::string("serial")
                                                            : std::string("address");
                         });

TEST(GigeCapture, SoftwareTriggerGivesOneFramePerTriggerAndSilenceIsNotALoss) {
  FakeCameraProcess fake(fake_camera("VIGORTRIG"));
  CameraConfig config = config_for(FakeCameraProcess::kAddress);
  config.trigger = "software";
  GigeCamera camera(config);
  FrameCollector frames(check_stock_pattern);
  camera.start(frames.callback());
  // Longer than frame_timeout_s: a triggered camera that answers is not taken as lost.
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(frames.size(), 0u);
  for (int i = 1; i <= 3; ++i) {
    camera.software_trigger();
    ASSERT_TRUE(frames.wait_for(static_cast<std::size_t>(i), 5s)) << "trigger " << i;
    std::this_thread::sleep_for(100ms);
  }
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(frames.size(), 3u);
  const auto stats = camera.statistics();
  EXPECT_TRUE(stats.connected);
  EXPECT_EQ(stats.reconnects, 0u);
  camera.stop();
  for (const auto& r : frames.records()) EXPECT_EQ(r.problem, "") << "frame " << r.frame_id;
}

TEST(GigeCapture, PublishesEachPixelFormatWithItsRosEncoding) {
  FakeCameraProcess fake(fake_camera("VIGORPF"));
  const std::tuple<const char*, const char*, int> formats[] = {{"Mono16", "mono16", 2},
                                                               {"BayerRG8", "bayer_rggb8", 1},
                                                               {"BayerBG8", "bayer_bggr8", 1},
                                                               {"RGB8", "rgb8", 3},
                                                               {"Mono8", "mono8", 1}};
  for (const auto& [format, encoding, bytes] : formats) {
    CameraConfig config = config_for(FakeCameraProcess::kAddress);
    config.pixel_format = format;
    config.width = 256;
    config.height = 128;
    GigeCamera camera(config);
    FrameCollector frames([&, bytes = bytes](const FrameView& f) -> std::string {
      if (f.stride != static_cast<std::size_t>(f.width * bytes)) return "stride";
      if (f.size != f.stride * static_cast<std::size_t>(f.height)) return "size";
      return "";
    });
    camera.start(frames.callback());
    ASSERT_TRUE(frames.wait_for(2, 10s)) << format;
    camera.stop();
    for (const auto& r : frames.records()) {
      EXPECT_EQ(r.encoding, encoding) << format;
      EXPECT_EQ(r.problem, "") << format;
      EXPECT_EQ(r.width, 256);
      EXPECT_EQ(r.height, 128);
    }
  }
}

TEST(GigeCapture, UnknownDeviceIsAnErrorNamingIt) {
  for (const std::string device : {"no-such-camera-42", "127.0.0.2"}) {
    try {
      GigeCamera camera(config_for(device));
      FAIL() << device << " opened";
    } catch (const vigor::camera_gige::DeviceError& e) {
      EXPECT_NE(std::string(e.what()).find(device), std::string::npos) << e.what();
    }
  }
}

TEST(GigeCapture, FeatureErrorsNameTheFeatureAndTheValue) {
  FakeCameraProcess fake(fake_camera("VIGORFEAT"));
  struct Case {
    std::function<void(CameraConfig&)> set;
    std::string feature;
    std::string value;
  };
  const Case cases[] = {
      {[](CameraConfig& c) { c.features = "NoSuchFeature=42"; }, "NoSuchFeature", "42"},
      {[](CameraConfig& c) { c.width = 5000; }, "Width", "5000"},
      {[](CameraConfig& c) { c.pixel_format = "YUV422Packed"; }, "PixelFormat", "YUV422Packed"},
      {[](CameraConfig& c) { c.trigger = "Line7"; }, "TriggerSource", "Line7"},
      {[](CameraConfig& c) { c.features = "TestRegister"; }, "TestRegister", ""},
  };
  for (const auto& test : cases) {
    CameraConfig config = config_for(FakeCameraProcess::kAddress);
    test.set(config);
    try {
      GigeCamera camera(config);
      ADD_FAILURE() << test.feature << " = " << test.value << " accepted";
    } catch (const vigor::camera_gige::FeatureError& e) {
      EXPECT_EQ(e.feature(), test.feature) << e.what();
      EXPECT_EQ(e.value(), test.value) << e.what();
      EXPECT_NE(std::string(e.what()).find(test.feature), std::string::npos) << e.what();
    }
  }
}

TEST(GigeCapture, ListsTheCameraFeatures) {
  FakeCameraProcess fake(fake_camera("VIGORLIST"));
  GigeCamera camera(config_for(FakeCameraProcess::kAddress));
  const auto features = camera.features();
  bool found_width = false, found_format = false;
  for (const auto& f : features) {
    if (f.name == "Width") {
      found_width = true;
      EXPECT_EQ(f.access, "RW");
      EXPECT_FALSE(f.value.empty());
    }
    if (f.name == "PixelFormat") {
      found_format = true;
      EXPECT_EQ(f.value, "Mono8");
    }
  }
  EXPECT_TRUE(found_width);
  EXPECT_TRUE(found_format);
}

}  // namespace
