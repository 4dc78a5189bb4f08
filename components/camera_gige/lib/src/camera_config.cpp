#include "vigor/camera_gige/camera_config.hpp"

#include <vigor/runtime/parameters.hpp>

namespace vigor::camera_gige {

void declare_parameters(runtime::Parameters& p, CameraConfig& c, const std::string& prefix) {
  const auto key = [&](const char* name) { return prefix + name; };
  p.declare(key("device"), c.device, "",
            "camera to open: IPv4 address, serial number or Aravis device id; empty opens the "
            "first camera found");
  p.declare(key("pixel_format"), c.pixel_format, "",
            "GenICam PixelFormat (Mono8, Mono16, BayerRG8, BayerGR8, BayerGB8, BayerBG8, RGB8, "
            "...); empty keeps the camera's");
  p.declare(key("roi.x"), c.offset_x, 0, "region of interest: OffsetX in pixels", {0, 65535});
  p.declare(key("roi.y"), c.offset_y, 0, "region of interest: OffsetY in pixels", {0, 65535});
  p.declare(key("roi.width"), c.width, 0,
            "region of interest width in pixels; 0: to the sensor's edge (all four roi values 0: "
            "keep the camera's region)",
            {0, 65535});
  p.declare(key("roi.height"), c.height, 0, "region of interest height in pixels; 0: to the edge",
            {0, 65535});
  p.declare(key("binning.x"), c.binning_x, 0, "horizontal binning; 0 keeps", {0, 64});
  p.declare(key("binning.y"), c.binning_y, 0, "vertical binning; 0 keeps", {0, 64});
  p.declare(key("exposure_us"), c.exposure_us, 0.0, "exposure time in microseconds; 0 keeps",
            {0.0, 1e8});
  p.declare(key("gain"), c.gain, -1.0, "gain (camera units, usually dB); negative keeps");
  p.declare(key("frame_rate"), c.frame_rate_hz, 0.0,
            "acquisition frame rate in Hz (free running); 0 keeps", {0.0, 100000.0});
  p.declare(key("trigger"), c.trigger, "off",
            "off (free running), software, or a hardware trigger source such as Line0");
  p.declare(key("features"), c.features, "",
            "further GenICam features set last, as 'Name=Value Name2=Value2'");
  p.declare(key("gev.packet_size"), c.packet_size, 0,
            "GVSP packet size in bytes; 0 negotiates the largest the path carries", {0, 65535});
  p.declare(key("gev.packet_delay_ns"), c.packet_delay_ns, 0,
            "inter-packet delay in nanoseconds (spreads bursts for switches); 0 keeps", {0, 1e9});
  p.declare(key("gev.socket_buffer_bytes"), c.socket_buffer_bytes, 0,
            "stream socket receive buffer in bytes; 0 sizes it to one frame's payload",
            {0, 1 << 30});
  p.declare(key("gev.packet_resend"), c.packet_resend, true,
            "ask the camera to resend lost GVSP packets");
  p.declare(key("capture.buffer_count"), c.buffer_count, 8, "frames in the buffer pool", {2, 256});
  p.declare(key("capture.frame_timeout_s"), c.frame_timeout_s, 2.0,
            "free running without a frame for this long: the camera is taken as lost and reopened",
            {0.1, 3600.0});
  p.declare(key("capture.reconnect_interval_s"), c.reconnect_interval_s, 1.0,
            "pause between attempts to reopen a lost camera", {0.05, 3600.0});
  p.declare(key("capture.clock_window_s"), c.clock_window_s, 10.0,
            "window of the running minimum that maps camera timestamps to host time",
            {0.1, 3600.0});
  p.declare(key("capture.timestamp"), c.timestamp, "estimated",
            "a frame's stamp: estimated (the camera's clock runs free: its timestamp mapped to "
            "host time by the running minimum of receive - camera, which also takes the smallest "
            "exposure-to-arrival delay for clock offset) or device (the camera's clock is this "
            "host's system clock: IEEE 1588 (PTP) synchronised cameras, or gige_sim on this "
            "host; the timestamp as it is, so two cameras exposed together get equal stamps)",
            {"estimated", "device"});
}

}  // namespace vigor::camera_gige
