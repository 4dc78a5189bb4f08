// camera_gige: a GigE Vision camera (vigor_camera_gige, Aravis) on DDS. Every complete frame goes
// from the Aravis buffer to the CameraPublisher (one copy, into a loaned camera/<id>/frame sample;
// camera/<id>/image only while someone listens); camera/<id>/info comes from a camera file.
// The capture thread never waits on DDS: without a free loan the frame is dropped and counted.
#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "vigor/camera_gige/camera_config.hpp"
#include "vigor/camera_gige/gige_camera.hpp"
#include "vigor/camera_publisher/camera_publisher.hpp"
#include "vigor/geometry/camera_model.hpp"
#include "vigor/runtime/component.hpp"
#include "vigor/runtime/stop_signal.hpp"

namespace vigor::camera_gige {
namespace {

using Clock = std::chrono::steady_clock;
// capture.timestamp=device: how far a synchronised camera clock may run ahead of ours (PTP
// keeps it within microseconds), and the longest exposure-to-arrival delay believed.
constexpr std::int64_t kDeviceClockSlackNs = 1'000'000;
constexpr std::int64_t kDeviceClockMaxDelayNs = 1'000'000'000;

struct CameraGigeConfig {
  CameraConfig camera;
  std::string camera_id, frame_id, camera_info_file;
  double open_timeout_s = 0;

  void declare(runtime::Parameters& p) {
    declare_parameters(p, camera);
    p.declare("camera_id", camera_id, "cam0",
              "<id> of the topics camera/<id>/frame, camera/<id>/image, camera/<id>/info");
    p.declare("frame_id", frame_id, "camera",
              "frame id of the images (the camera's optical frame)");
    p.declare("camera_info_file", camera_info_file, "",
              "camera file (ROS camera_info YAML or OpenCV calibration file) published on "
              "camera/<id>/info; empty: no info published");
    p.declare("open_timeout_s", open_timeout_s, 10.0,
              "at start, keep trying to open the camera this long, then exit 1 naming it (0: one "
              "attempt)",
              {0.0, 3600.0});
  }
};

std::optional<geometry::CameraIntrinsics> load_info(const CameraGigeConfig& c) {
  if (c.camera_info_file.empty()) return std::nullopt;
  try {
    return geometry::load_camera_info_yaml(c.camera_info_file);
  } catch (const std::exception& e) {
    throw runtime::ConfigError(std::string("camera_info_file: ") + e.what());
  }
}

// A camera that is not there yet at start is waited for (a launch may start us before the camera
// has booted); a camera that refuses a setting is a configuration error at once.
std::unique_ptr<GigeCamera> open_camera(const CameraConfig& config, double timeout_s,
                                        runtime::HealthReporter& health) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  for (int attempt = 1;; ++attempt) {
    try {
      return std::make_unique<GigeCamera>(config);
    } catch (const FeatureError& e) {
      throw runtime::ConfigError(e.what());
    } catch (const DeviceError& e) {
      if (Clock::now() >= deadline || runtime::StopSignal::requested()) throw;
      if (attempt == 1) spdlog::warn("{}; retrying for up to {} s", e.what(), timeout_s);
      health.set(msg::HEALTH_WARNING, std::string("camera not found: ") + e.what());
      runtime::StopSignal::wait_for(
          std::chrono::nanoseconds(static_cast<int64_t>(config.reconnect_interval_s * 1e9)));
    }
  }
}

class CameraGige {
 public:
  CameraGige(runtime::Context& ctx, const CameraGigeConfig& config)
      : ctx_(ctx),
        config_(config),
        info_(load_info(config)),
        publisher_(ctx.participant(), config.camera_id, config.frame_id),
        camera_(open_camera(config.camera, config.open_timeout_s, ctx.health())) {
    if (info_) {
      publisher_.publish_info(*info_);
    } else {
      spdlog::warn("no camera_info_file: nothing is published on {}", publisher_.topic("info"));
    }
    const DeviceInfo device = camera_->device_info();
    ctx.health().set(msg::HEALTH_OK, "streaming from " + device.id + " at " + device.address);
    camera_->start(
        [this](const FrameView& f) { on_frame(f); },
        [this](bool connected, const std::string& reason) { on_connection(connected, reason); });
    ctx.every(std::chrono::milliseconds(500), [this] { report(); });
  }
  ~CameraGige() { camera_->stop(); }
  CameraGige(const CameraGige&) = delete;
  CameraGige& operator=(const CameraGige&) = delete;

 private:
  // On the capture thread, inside the Aravis buffer's lifetime.
  void on_frame(const FrameView& f) {
    if (!size_checked_) check_size(f);
    publisher_.publish(f.host_timestamp_ns, {f.data, f.size, static_cast<uint32_t>(f.width),
                                             static_cast<uint32_t>(f.height),
                                             static_cast<uint32_t>(f.stride), f.encoding});
  }

  void check_size(const FrameView& f) {
    size_checked_ = true;
    if (info_ && (info_->width != f.width || info_->height != f.height)) {
      spdlog::warn("{} is {}x{} but the camera sends {}x{}: the calibration does not fit",
                   config_.camera_info_file, info_->width, info_->height, f.width, f.height);
    }
  }

  void on_connection(bool connected, const std::string& reason) {
    std::lock_guard lock(mutex_);
    lost_reason_ = connected ? "" : reason;
    // Stats go out with the severity change, so the sample that says "lost" says it twice.
    ctx_.health().set_stat("connected", connected ? 1 : 0);
    ctx_.health().set(connected ? msg::HEALTH_OK : msg::HEALTH_WARNING,
                      connected ? "streaming again" : "camera lost: " + reason + "; reconnecting");
  }

  void report() {
    const CaptureStatistics s = camera_->statistics();
    auto& h = ctx_.health();
    h.set_stat("fps", s.frames_per_second);
    h.set_stat("completed", static_cast<double>(s.completed));
    h.set_stat("failed", static_cast<double>(s.failed));
    h.set_stat("underruns", static_cast<double>(s.underruns));
    h.set_stat("resent", static_cast<double>(s.resent_packets));
    h.set_stat("missing_packets", static_cast<double>(s.missing_packets));
    h.set_stat("reconnects", static_cast<double>(s.reconnects));
    h.set_stat("delivered", static_cast<double>(s.delivered));
    h.set_stat("rejected", static_cast<double>(s.rejected));
    publisher_.report(h);
    h.set_stat("connected", s.connected ? 1 : 0);
    if (s.has_clock_offset)
      h.set_stat("clock_offset_ms", static_cast<double>(s.clock_offset_ns) * 1e-6);
    std::lock_guard lock(mutex_);
    if (!s.connected) {
      h.set(msg::HEALTH_WARNING,
            "camera lost" + (lost_reason_.empty() ? "" : ": " + lost_reason_) + "; reconnecting");
      return;
    }
    // With device stamps the offset is the shortest exposure-to-arrival delay: a frame arriving
    // before it was exposed, or a second late at best, means the camera's clock is not ours and
    // its stamps would not pair with anything stamped on this host.
    const bool clock_wrong =
        config_.camera.timestamp == "device" && s.has_clock_offset &&
        (s.clock_offset_ns < -kDeviceClockSlackNs || s.clock_offset_ns > kDeviceClockMaxDelayNs);
    if (clock_wrong) {
      h.set(msg::HEALTH_WARNING,
            "capture.timestamp=device but the camera's clock is " +
                std::to_string(static_cast<double>(s.clock_offset_ns) * 1e-9) +
                " s off this host's: synchronise it (PTP) or use capture.timestamp=estimated");
    } else if (clock_warned_) {
      h.set(msg::HEALTH_OK, "streaming");
    }
    clock_warned_ = clock_wrong;
  }

  runtime::Context& ctx_;
  const CameraGigeConfig& config_;
  std::optional<geometry::CameraIntrinsics> info_;
  camera_publisher::CameraPublisher publisher_;  // the capture thread publishes, report() reads
  bool size_checked_ = false;
  std::mutex mutex_;
  std::string lost_reason_;
  bool clock_warned_ = false;           // report() only
  std::unique_ptr<GigeCamera> camera_;  // last: its thread calls into everything above
};

}  // namespace
}  // namespace vigor::camera_gige

int main(int argc, char** argv) {
  return vigor::runtime::component_main<vigor::camera_gige::CameraGige,
                                        vigor::camera_gige::CameraGigeConfig>(
      argc, argv, "camera_gige",
      "GigE Vision camera (Aravis) on DDS: camera/<id>/frame (loaned), camera/<id>/image "
      "(compact, while someone listens), camera/<id>/info; capture statistics in its health.");
}
