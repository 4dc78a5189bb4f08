#pragma once
// A GigE Vision camera driven through Aravis: open, configure, capture on a thread of its own,
// deliver complete frames only, and survive the camera going away and coming back.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vigor/camera_gige/camera_config.hpp"
#include "vigor/camera_gige/errors.hpp"

namespace vigor::camera_gige {

// One complete frame, valid only during the frame callback (it points into the buffer pool).
struct FrameView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t stride = 0;                 // bytes per row
  std::size_t size = 0;                   // bytes of image data (stride * height)
  std::string_view encoding;              // ROS encoding, "mono8"
  std::string_view pixel_format;          // GenICam name, "Mono8"
  std::uint64_t frame_id = 0;             // the camera's block id
  std::int64_t camera_timestamp_ns = 0;   // camera clock
  std::int64_t host_timestamp_ns = 0;     // camera timestamp mapped to host (system clock) time
  std::int64_t receive_timestamp_ns = 0;  // host time its first packet arrived
};

struct CaptureStatistics {
  std::uint64_t completed = 0;       // frames Aravis assembled completely
  std::uint64_t failed = 0;          // frames Aravis gave up on (missing packets, timeout, size)
  std::uint64_t underruns = 0;       // frames lost because no buffer was free
  std::uint64_t resent_packets = 0;  // packets the camera sent again on request
  std::uint64_t missing_packets = 0;
  std::uint64_t delivered = 0;     // frames handed to the callback
  std::uint64_t rejected = 0;      // complete frames not delivered (unknown pixel format, size)
  std::uint64_t reconnects = 0;    // times the camera was reopened after a loss
  double frames_per_second = 0.0;  // delivered frames per second, over the last second or so
  bool connected = false;
  // Smallest (receive - camera timestamp) over capture.clock_window_s, in ns: the clock offset
  // plus the shortest exposure-to-arrival delay. With capture.timestamp = device it is that
  // delay alone; seconds or negative mean the camera's clock is not this host's.
  std::int64_t clock_offset_ns = 0;
  bool has_clock_offset = false;
};

struct DeviceInfo {
  std::string id;  // Aravis device id
  std::string vendor;
  std::string model;
  std::string serial;
  std::string address;
};

struct FeatureInfo {
  std::string name;
  std::string type;    // "Integer", "Float", "Enumeration", "Command", "Category", ...
  std::string access;  // "RO", "RW", "WO"
  std::string value;   // empty for commands and categories
  int depth = 0;       // nesting below the Root category
  bool available = true;
};

// Lists the cameras Aravis discovers.
std::vector<DeviceInfo> discover_cameras();

class GigeCamera {
 public:
  using FrameCallback = std::function<void(const FrameView&)>;
  // Called from the capture thread when the camera is lost (connected == false) or back.
  using ConnectionCallback = std::function<void(bool connected, const std::string& reason)>;

  // Opens and configures the camera; throws DeviceError or FeatureError.
  explicit GigeCamera(CameraConfig config);
  ~GigeCamera();
  GigeCamera(const GigeCamera&) = delete;
  GigeCamera& operator=(const GigeCamera&) = delete;

  // Starts streaming; `on_frame` runs on the capture thread for every complete frame.
  void start(FrameCallback on_frame, ConnectionCallback on_connection = {});
  // Stops streaming and joins the capture thread. Idempotent.
  void stop();

  CaptureStatistics statistics() const;
  DeviceInfo device_info() const;
  // The whole GenICam feature tree from its Root category (reads every readable feature).
  // Only while not streaming (the capture thread owns the device then).
  std::vector<FeatureInfo> features() const;
  // Camera-side payload per frame in bytes.
  std::size_t payload_bytes() const;
  int packet_size() const;

  // With trigger = "software": one frame per call.
  void software_trigger();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vigor::camera_gige
