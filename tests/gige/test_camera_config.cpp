#include <gtest/gtest.h>

#include <vigor/camera_gige/camera_config.hpp>
#include <vigor/gige_sim/simulated_camera.hpp>
#include <vigor/runtime/parameters.hpp>

namespace {

using vigor::camera_gige::CameraConfig;

TEST(CameraConfig, LoadsEveryDeclaredKey) {
  CameraConfig c;
  vigor::runtime::Parameters p("camera_gige");
  vigor::camera_gige::declare_parameters(p, c);
  p.load_string(R"(
device: GV01
pixel_format: BayerRG8
roi: {x: 8, y: 4, width: 640, height: 480}
binning: {x: 2, y: 2}
exposure_us: 5000
gain: 3.5
frame_rate: 60
trigger: software
features: "GainAuto=Off"
gev: {packet_size: 8192, packet_delay_ns: 2000, socket_buffer_bytes: 4000000, packet_resend: false}
capture: {buffer_count: 16, frame_timeout_s: 0.5, reconnect_interval_s: 0.25, clock_window_s: 5,
          timestamp: device}
)",
                "test.yaml");
  EXPECT_EQ(c.device, "GV01");
  EXPECT_EQ(c.pixel_format, "BayerRG8");
  EXPECT_EQ(c.offset_x, 8);
  EXPECT_EQ(c.offset_y, 4);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_EQ(c.binning_x, 2);
  EXPECT_DOUBLE_EQ(c.exposure_us, 5000);
  EXPECT_DOUBLE_EQ(c.gain, 3.5);
  EXPECT_DOUBLE_EQ(c.frame_rate_hz, 60);
  EXPECT_EQ(c.trigger, "software");
  EXPECT_EQ(c.features, "GainAuto=Off");
  EXPECT_EQ(c.packet_size, 8192);
  EXPECT_EQ(c.packet_delay_ns, 2000);
  EXPECT_EQ(c.socket_buffer_bytes, 4000000);
  EXPECT_FALSE(c.packet_resend);
  EXPECT_EQ(c.buffer_count, 16);
  EXPECT_DOUBLE_EQ(c.frame_timeout_s, 0.5);
  EXPECT_DOUBLE_EQ(c.reconnect_interval_s, 0.25);
  EXPECT_DOUBLE_EQ(c.clock_window_s, 5);
  EXPECT_EQ(c.timestamp, "device");
}

TEST(CameraConfig, OutOfRangeValueNamesTheKey) {
  CameraConfig c;
  vigor::runtime::Parameters p("camera_gige");
  vigor::camera_gige::declare_parameters(p, c, "camera.");
  try {
    p.set_override("camera.capture.buffer_count=1");
    FAIL() << "buffer_count=1 accepted";
  } catch (const vigor::runtime::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.capture.buffer_count"), std::string::npos)
        << e.what();
  }
  EXPECT_NE(p.defaults_as_yaml().find("packet_size"), std::string::npos);
  EXPECT_THROW(p.set_override("camera.capture.timestamp=ptp"), vigor::runtime::ConfigError);
  EXPECT_EQ(c.timestamp, "estimated");
}

TEST(SimulatedCameraConfig, RefusesWhatTheFakeCameraCannotServe) {
  vigor::gige_sim::SimulatedCameraConfig c;
  c.pixel_format = "Mono16";
  try {
    vigor::gige_sim::SimulatedGigeCamera sim(c);
    FAIL() << "Mono16 accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Mono16"), std::string::npos) << e.what();
  }
  c.pixel_format = "Mono8";
  c.frame_rate_hz = 5000;
  EXPECT_THROW(vigor::gige_sim::SimulatedGigeCamera sim(c), std::runtime_error);
}

}  // namespace
