#pragma once
// One open connection to a camera: the ArvCamera configured from a CameraConfig, its stream and
// buffer pool. Lost cameras are dropped whole and a new session is opened (private header).

#include <atomic>
#include <cstdint>

#include "aravis_support.hpp"
#include "vigor/camera_gige/camera_config.hpp"
#include "vigor/camera_gige/gige_camera.hpp"

namespace vigor::camera_gige::detail {

struct StreamCounters {
  std::uint64_t completed = 0;
  std::uint64_t failed = 0;
  std::uint64_t underruns = 0;
  std::uint64_t resent_packets = 0;
  std::uint64_t missing_packets = 0;
};

class CameraSession {
 public:
  // Opens, configures, creates the stream and fills its buffer pool. Throws DeviceError or
  // FeatureError.
  explicit CameraSession(const CameraConfig& config);
  ~CameraSession();
  CameraSession(const CameraSession&) = delete;
  CameraSession& operator=(const CameraSession&) = delete;

  void start_acquisition();
  ArvBuffer* pop(std::uint64_t timeout_us) {
    return arv_stream_timeout_pop_buffer(stream_.get(), timeout_us);
  }
  void push(ArvBuffer* buffer) { arv_stream_push_buffer(stream_.get(), buffer); }

  // Set by Aravis' heartbeat thread when the camera stops answering or gives control away.
  bool control_lost() const { return control_lost_.load(); }
  // A register read that a live camera answers.
  bool answers();
  void software_trigger();
  // The camera is gone: the destructor then skips AcquisitionStop, which could only time out.
  void mark_lost() { acquiring_ = false; }

  StreamCounters counters() const;
  const DeviceInfo& info() const { return info_; }
  bool free_running() const { return free_running_; }
  std::size_t payload_bytes() const { return payload_; }
  int packet_size() const { return packet_size_; }
  ArvDevice* device() const { return arv_camera_get_device(camera_.get()); }

 private:
  void configure(const CameraConfig& config);
  void configure_transport(const CameraConfig& config);
  void create_stream(const CameraConfig& config);
  static void on_control_lost(ArvDevice* device, gpointer self);

  GObjectPtr<ArvCamera> camera_;
  GObjectPtr<ArvStream> stream_;
  std::atomic<bool> control_lost_{false};
  bool acquiring_ = false;
  bool free_running_ = true;
  std::size_t payload_ = 0;
  int packet_size_ = 0;
  DeviceInfo info_;
};

}  // namespace vigor::camera_gige::detail
