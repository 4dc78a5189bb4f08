// gige_sim (ArvGvFakeCamera fed by a frame source) captured by camera_gige through Aravis'
// GigE Vision stack on loopback.

#include <gtest/gtest.h>

#include <vigor/camera_gige/gige_camera.hpp>
#include <vigor/gige_sim/simulated_camera.hpp>
#include <vigor/gige_sim/test_pattern.hpp>

#include "fake_camera_process.hpp"
#include "frame_collector.hpp"

namespace {

using namespace std::chrono_literals;
using vigor::camera_gige::CameraConfig;
using vigor::camera_gige::FrameView;
using vigor::camera_gige::GigeCamera;
using vigor::camera_gige::testing::FrameCollector;
using vigor::gige_sim::SimulatedCameraConfig;
using vigor::gige_sim::SimulatedGigeCamera;

// A pattern that differs from frame to frame and from pixel to pixel, unlike the ramp's
// diagonals, so that a row or a frame out of place shows.
std::uint8_t coded(std::uint64_t frame, int x, int y) {
  return static_cast<std::uint8_t>((x * 7 + y * 13 + frame * 3 + (x * y) / 5) & 0xff);
}

void coded_source(std::uint64_t frame, std::uint8_t* data, int width, int height,
                  std::size_t stride) {
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) data[y * stride + x] = coded(frame, x, y);
  }
}

std::string check_coded(const FrameView& frame) {
  if (frame.encoding != "mono8") return "encoding " + std::string(frame.encoding);
  for (int y = 0; y < frame.height; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      const auto got = frame.data[y * frame.stride + x];
      if (got != coded(frame.frame_id, x, y)) {
        return "frame " + std::to_string(frame.frame_id) + " pixel (" + std::to_string(x) + "," +
               std::to_string(y) + ") = " + std::to_string(got) + ", expected " +
               std::to_string(coded(frame.frame_id, x, y));
      }
    }
  }
  return "";
}

SimulatedCameraConfig sim_config(int width, int height, double rate) {
  SimulatedCameraConfig c;
  c.address = "127.0.0.1";
  c.serial = "VIGORSIM";
  c.width = width;
  c.height = height;
  c.frame_rate_hz = rate;
  return c;
}

CameraConfig capture_config() {
  CameraConfig c;
  c.device = "127.0.0.1";
  return c;
}

void expect_all_good(const FrameCollector& frames, int width, int height) {
  for (const auto& r : frames.records()) {
    EXPECT_EQ(r.problem, "");
    EXPECT_EQ(r.width, width);
    EXPECT_EQ(r.height, height);
  }
}

TEST(GigeSim, FramesFromTheFrameSourceArriveIntact) {
  SimulatedGigeCamera sim(sim_config(640, 480, 60), coded_source);
  GigeCamera camera(capture_config());
  EXPECT_EQ(camera.device_info().serial, "VIGORSIM");
  EXPECT_EQ(camera.payload_bytes(), 640u * 480u);
  FrameCollector frames(check_coded);
  camera.start(frames.callback());
  ASSERT_TRUE(frames.wait_for(30, 20s)) << frames.size() << " frames";
  camera.stop();
  expect_all_good(frames, 640, 480);
  EXPECT_GE(sim.frames_rendered(), 30u);
  EXPECT_EQ(camera.statistics().failed, 0u);
}

// Free running, a frame's device timestamp is its exposure instant: the multiple of the frame
// period it was made for, on this host's system clock (so capture.timestamp=device takes it as
// host time, and two cameras at one rate stamp a common exposure alike).
TEST(GigeSim, FramesAreStampedWithTheirExposureInstantOnTheFramePeriodGrid) {
  SimulatedGigeCamera sim(sim_config(320, 240, 50), coded_source);
  CameraConfig config = capture_config();
  config.timestamp = "device";
  GigeCamera camera(config);
  FrameCollector frames(check_coded);
  camera.start(frames.callback());
  ASSERT_TRUE(frames.wait_for(10, 10s)) << frames.size() << " frames";
  camera.stop();
  expect_all_good(frames, 320, 240);
  for (const auto& r : frames.records()) {
    EXPECT_EQ(r.host_timestamp_ns % 20'000'000, 0) << r.host_timestamp_ns;
    EXPECT_GE(r.receive_timestamp_ns, r.host_timestamp_ns);
    EXPECT_LT(r.receive_timestamp_ns - r.host_timestamp_ns, 1'000'000'000);
  }
}

TEST(GigeSim, TheFrameSourceRendersTheRegionTheClientAsksFor) {
  SimulatedGigeCamera sim(sim_config(640, 480, 30), coded_source);
  CameraConfig config = capture_config();
  config.width = 320;
  config.height = 200;
  GigeCamera camera(config);
  FrameCollector frames(check_coded);
  camera.start(frames.callback());
  ASSERT_TRUE(frames.wait_for(5, 10s));
  camera.stop();
  expect_all_good(frames, 320, 200);
}

TEST(GigeSim, ServesA2448x2048Sensor) {
  SimulatedGigeCamera sim(sim_config(2448, 2048, 5), coded_source);
  CameraConfig config = capture_config();
  config.packet_size = 8192;
  config.buffer_count = 4;
  GigeCamera camera(config);
  EXPECT_EQ(camera.payload_bytes(), 2448u * 2048u);
  FrameCollector frames(check_coded);
  camera.start(frames.callback());
  ASSERT_TRUE(frames.wait_for(3, 20s))
      << frames.size() << " frames, failed " << camera.statistics().failed;
  camera.stop();
  expect_all_good(frames, 2448, 2048);
}

TEST(GigeSim, RefusesAnAddressItCannotServe) {
  SimulatedGigeCamera first(sim_config(64, 64, 10));
  for (const std::string address : {"127.0.0.1", "127.0.0.2"}) {
    auto config = sim_config(64, 64, 10);
    config.address = address;
    try {
      SimulatedGigeCamera second(config);
      ADD_FAILURE() << "second camera on " << address;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(address), std::string::npos) << e.what();
    }
  }
}

TEST(GigeSim, TheProgramServesTheStockPatternLikeTheStockCamera) {
  auto options = vigor::camera_gige::testing::fake_camera("VIGORPROC");
  options.program = vigor::camera_gige::testing::bin_path("gige_sim");
  options.extra_args = {"--width", "512", "--height", "512", "--frame-rate", "25"};
  vigor::camera_gige::testing::FakeCameraProcess fake(options);
  CameraConfig config = capture_config();
  config.device = "VIGORPROC";
  GigeCamera camera(config);
  FrameCollector frames([](const FrameView& frame) -> std::string {
    std::string why;
    const auto shift = vigor::gige_sim::match_diagonal_ramp(frame.data, frame.width, frame.height,
                                                            frame.stride, &why);
    if (!shift) return why;
    if (static_cast<std::uint64_t>(*shift) != frame.frame_id % 255) return "shift != frame id";
    return "";
  });
  camera.start(frames.callback());
  ASSERT_TRUE(frames.wait_for(10, 20s));
  camera.stop();
  expect_all_good(frames, 512, 512);
}

}  // namespace
