// camera_gige: a GigE Vision camera (vigor_gige_capture, Aravis) on DDS. Every complete frame is
// copied once, from the Aravis buffer into a loaned camera/<id>/frame sample; camera/<id>/image
// (compact) is filled only while someone listens; camera/<id>/info comes from a camera_info YAML.
// The capture thread never waits on DDS: without a free loan the frame is dropped and counted.
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "vigor/convert/convert.hpp"
#include "vigor/geometry/camera_model.hpp"
#include "vigor/gige/camera_config.hpp"
#include "vigor/gige/gige_camera.hpp"
#include "vigor/runtime/component.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/stop_signal.hpp"
#include "vigor/runtime/time.hpp"

namespace vigor::gige {
namespace {

using Clock = std::chrono::steady_clock;

struct CameraGigeConfig {
  CameraConfig camera;
  std::string camera_id, frame_id, camera_info_file;
  double open_timeout_s = 0;

  void declare(runtime::Parameters& p) {
    declare_parameters(p, camera);
    p.declare("camera_id", camera_id, "cam0",
              "<id> of the topics camera/<id>/frame, camera/<id>/image, camera/<id>/info");
    p.declare("frame_id", frame_id, "camera", "frame id of the images (the camera's optical frame)");
    p.declare("camera_info_file", camera_info_file, "",
              "camera_info YAML published on camera/<id>/info; empty: no info published");
    p.declare("open_timeout_s", open_timeout_s, 10.0,
              "at start, keep trying to open the camera this long, then exit 1 naming it (0: one "
              "attempt)",
              {0.0, 3600.0});
  }
};

template <size_t N>
void copy_string(std::array<char, N>& to, std::string_view from) {
  to.fill('\0');
  std::memcpy(to.data(), from.data(), std::min(from.size(), N - 1));
}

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
        frame_pub_(ctx.participant(), topic("frame"), runtime::QosKind::kImageFrame),
        image_pub_(ctx.participant(), topic("image"), runtime::QosKind::kImage),
        info_pub_(ctx.participant(), topic("info"), runtime::QosKind::kLatched),
        camera_(open_camera(config.camera, config.open_timeout_s, ctx.health())) {
    if (info_) {
      msg::CameraInfo info = convert::to_camera_info(*info_);
      info.header().stamp_ns(runtime::now_ns());
      info.header().frame_id(config.frame_id);
      info_pub_.publish(info);
    } else {
      spdlog::warn("no camera_info_file: nothing is published on {}", topic("info"));
    }
    const DeviceInfo device = camera_->device_info();
    ctx.health().set(msg::HEALTH_OK, "streaming from " + device.id + " at " + device.address);
    camera_->start([this](const FrameView& f) { on_frame(f); },
                   [this](bool connected, const std::string& reason) {
                     on_connection(connected, reason);
                   });
    ctx.every(std::chrono::milliseconds(500), [this] { report(); });
  }
  ~CameraGige() { camera_->stop(); }
  CameraGige(const CameraGige&) = delete;
  CameraGige& operator=(const CameraGige&) = delete;

 private:
  std::string topic(const char* leaf) const { return "camera/" + config_.camera_id + "/" + leaf; }

  // On the capture thread, inside the Aravis buffer's lifetime.
  void on_frame(const FrameView& f) {
    const uint64_t seq = ++seq_;
    if (!size_checked_) check_size(f);
    if (msg::ImageFrame* s = frame_pub_.loan()) {
      if (f.size > s->data().size()) {
        frame_pub_.discard_loan(s);
        ++oversize_;
        return;
      }
      s->stamp_ns(f.host_timestamp_ns);
      s->seq(seq);
      copy_string(s->frame_id(), config_.frame_id);
      s->width(static_cast<uint32_t>(f.width));
      s->height(static_cast<uint32_t>(f.height));
      copy_string(s->encoding(), f.encoding);
      s->is_bigendian(0);
      s->step(static_cast<uint32_t>(f.stride));
      s->data_size(static_cast<uint32_t>(f.size));
      const auto copy_start = Clock::now();
      std::memcpy(s->data().data(), f.data, f.size);  // the one copy
      copy_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - copy_start)
                      .count();
      frame_pub_.publish_loan(s);
      ++published_;
    } else {
      ++no_loan_;  // every slot still held by readers: drop rather than wait
    }
    if (image_pub_.matched() > 0) {
      image_.header().stamp_ns(f.host_timestamp_ns);
      image_.header().seq(seq);
      image_.header().frame_id(config_.frame_id);
      image_.width(static_cast<uint32_t>(f.width));
      image_.height(static_cast<uint32_t>(f.height));
      image_.encoding(std::string(f.encoding));
      image_.is_bigendian(0);
      image_.step(static_cast<uint32_t>(f.stride));
      image_.data().assign(f.data, f.data + f.size);
      image_pub_.publish(image_);
    }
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
    const uint64_t published = published_.load();
    const uint64_t copy_ns = copy_ns_.load();
    if (published > published_at_report_) {
      h.set_stat("copy_us", static_cast<double>(copy_ns - copy_ns_at_report_) / 1e3 /
                                static_cast<double>(published - published_at_report_));
    }
    published_at_report_ = published;
    copy_ns_at_report_ = copy_ns;
    h.set_stat("published", static_cast<double>(published));
    h.set_stat("dropped_no_loan", static_cast<double>(no_loan_.load()));
    h.set_stat("dropped_oversize", static_cast<double>(oversize_.load()));
    h.set_stat("connected", s.connected ? 1 : 0);
    std::lock_guard lock(mutex_);
    if (!s.connected) {
      h.set(msg::HEALTH_WARNING,
            "camera lost" + (lost_reason_.empty() ? "" : ": " + lost_reason_) + "; reconnecting");
    }
  }

  runtime::Context& ctx_;
  const CameraGigeConfig& config_;
  std::optional<geometry::CameraIntrinsics> info_;
  runtime::Publisher<msg::ImageFrame> frame_pub_;
  runtime::Publisher<msg::Image> image_pub_;
  runtime::Publisher<msg::CameraInfo> info_pub_;
  msg::Image image_;  // capture thread only; keeps its buffer from frame to frame
  bool size_checked_ = false;
  std::atomic<uint64_t> seq_{0}, published_{0}, no_loan_{0}, oversize_{0}, copy_ns_{0};
  uint64_t published_at_report_ = 0, copy_ns_at_report_ = 0;  // report() only
  std::mutex mutex_;
  std::string lost_reason_;
  std::unique_ptr<GigeCamera> camera_;  // last: its thread calls into everything above
};

}  // namespace
}  // namespace vigor::gige

int main(int argc, char** argv) {
  return vigor::runtime::component_main<vigor::gige::CameraGige, vigor::gige::CameraGigeConfig>(
      argc, argv, "camera_gige",
      "GigE Vision camera (Aravis) on DDS: camera/<id>/frame (loaned), camera/<id>/image "
      "(compact, while someone listens), camera/<id>/info; capture statistics in its health.");
}
