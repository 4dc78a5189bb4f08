#pragma once
// What camera_gige opens and how it configures the camera. Zero or empty values mean "leave the
// camera's own setting" so that a camera commissioned with its vendor tool keeps its settings.

#include <string>

namespace vigor::runtime {
class Parameters;
}

namespace vigor::camera_gige {

struct CameraConfig {
  // IPv4 address, serial number or Aravis device id ("Aravis-Fake-GV01"); empty: first camera.
  std::string device;

  std::string pixel_format;  // "Mono8", "Mono16", "BayerRG8", "RGB8", ...; empty keeps
  int offset_x = 0;
  int offset_y = 0;
  int width = 0;      // 0: full sensor width (after binning) minus offset_x
  int height = 0;     // 0: full sensor height (after binning) minus offset_y
  int binning_x = 0;  // 0 keeps
  int binning_y = 0;
  double exposure_us = 0.0;     // 0 keeps
  double gain = -1.0;           // < 0 keeps
  double frame_rate_hz = 0.0;   // 0 keeps
  std::string trigger = "off";  // "off" (free running), "software", or a trigger source ("Line0")
  // Further features as "Name=Value Name2=Value2", applied last, in order.
  std::string features;

  int packet_size =
      0;  // bytes; 0 negotiates the largest that passes (arv_camera_gv_auto_packet_size)
  int packet_delay_ns = 0;      // inter-packet delay; 0 keeps
  int socket_buffer_bytes = 0;  // receive socket buffer; 0 sizes it to the payload
  bool packet_resend = true;    // ask the camera to resend lost packets

  int buffer_count = 8;          // frames in the buffer pool
  double frame_timeout_s = 2.0;  // free running and no frame for this long: camera is gone
  double reconnect_interval_s = 1.0;
  double clock_window_s = 10.0;  // sliding window of the camera-to-host clock offset estimate
  // How a frame's host stamp is made from the camera's timestamp: "estimated" (the camera's
  // clock runs free: mapped to host time by ClockOffsetEstimator) or "device" (the camera's
  // clock already is this host's system clock, PTP-synchronised or simulated on this host: the
  // timestamp is taken as it is, so cameras exposed together carry equal stamps).
  std::string timestamp = "estimated";
};

// Declares every field as a parameter ("<prefix>device", "<prefix>roi.width", ...) bound to
// `config`, with its default, description and allowed range.
void declare_parameters(runtime::Parameters& parameters, CameraConfig& config,
                        const std::string& prefix = "");

}  // namespace vigor::camera_gige
