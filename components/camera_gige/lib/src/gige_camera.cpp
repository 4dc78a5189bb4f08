#include "vigor/camera_gige/gige_camera.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "aravis_support.hpp"
#include "camera_session.hpp"
#include "vigor/camera_gige/clock_offset.hpp"
#include "vigor/camera_gige/pixel_format.hpp"

namespace vigor::camera_gige {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::uint64_t kPopTimeoutUs = 100'000;
constexpr auto kStatisticsPeriod = std::chrono::milliseconds(200);
constexpr auto kRetryLogPeriod = std::chrono::seconds(10);

std::int64_t system_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(s * 1e9));
}

detail::StreamCounters operator+(detail::StreamCounters a, const detail::StreamCounters& b) {
  a.completed += b.completed;
  a.failed += b.failed;
  a.underruns += b.underruns;
  a.resent_packets += b.resent_packets;
  a.missing_packets += b.missing_packets;
  return a;
}

}  // namespace

std::vector<DeviceInfo> discover_cameras() { return detail::discover(); }

struct GigeCamera::Impl {
  explicit Impl(CameraConfig c)
      : config(std::move(c)),
        device_stamps(config.timestamp == "device"),
        clock(seconds(config.clock_window_s).count()) {
    if (config.timestamp != "estimated" && config.timestamp != "device") {
      throw std::invalid_argument("capture.timestamp '" + config.timestamp +
                                  "': expected estimated or device");
    }
    session = std::make_unique<detail::CameraSession>(config);
    info = session->info();
    stats.connected = true;
  }

  void run();
  bool reopen();
  void drop_session(const std::string& reason);
  void handle(ArvBuffer* buffer);
  void publish_statistics(bool force);

  std::string name() const { return config.device.empty() ? info.id : config.device; }

  CameraConfig config;
  const bool device_stamps;
  FrameCallback on_frame;
  ConnectionCallback on_connection;

  // The capture thread replaces the session; other threads lock to use it.
  mutable std::mutex session_mutex;
  std::unique_ptr<detail::CameraSession> session;
  DeviceInfo info;

  std::thread thread;
  std::atomic<bool> stop_requested{false};

  // Closing a lost camera waits for GVCP timeouts (seconds): done off the capture thread.
  struct Reaper {
    std::thread thread;
    std::shared_ptr<std::atomic<bool>> done;
  };
  std::vector<Reaper> reapers;
  void reap(bool all);

  // Capture-thread state.
  ClockOffsetEstimator clock;
  detail::StreamCounters past_sessions;  // counters of the sessions already dropped
  std::uint64_t delivered = 0;
  std::uint64_t rejected = 0;
  std::uint64_t reconnects = 0;
  Clock::time_point last_buffer = Clock::now();
  Clock::time_point last_statistics = Clock::now();
  Clock::time_point last_fps_time = Clock::now();
  std::uint64_t delivered_at_last_fps = 0;
  double fps = 0.0;
  bool warned_format = false;

  mutable std::mutex stats_mutex;
  CaptureStatistics stats;
};

GigeCamera::GigeCamera(CameraConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {
  spdlog::info("camera '{}': opened {} {} serial {} at {} (packet size {} B, payload {} B)",
               impl_->name(), impl_->info.vendor, impl_->info.model, impl_->info.serial,
               impl_->info.address, impl_->session->packet_size(), impl_->session->payload_bytes());
}

GigeCamera::~GigeCamera() { stop(); }

void GigeCamera::start(FrameCallback on_frame, ConnectionCallback on_connection) {
  if (impl_->thread.joinable()) return;
  impl_->on_frame = std::move(on_frame);
  impl_->on_connection = std::move(on_connection);
  {
    std::lock_guard lock(impl_->session_mutex);
    if (impl_->session) impl_->session->start_acquisition();
  }
  impl_->stop_requested = false;
  impl_->last_buffer = Clock::now();
  impl_->thread = std::thread([this] { impl_->run(); });
}

void GigeCamera::stop() {
  impl_->stop_requested = true;
  if (impl_->thread.joinable()) impl_->thread.join();
  {
    std::lock_guard lock(impl_->session_mutex);
    impl_->session.reset();
  }
  impl_->reap(true);
}

CaptureStatistics GigeCamera::statistics() const {
  std::lock_guard lock(impl_->stats_mutex);
  return impl_->stats;
}

DeviceInfo GigeCamera::device_info() const {
  std::lock_guard lock(impl_->session_mutex);
  return impl_->info;
}

std::vector<FeatureInfo> GigeCamera::features() const {
  std::lock_guard lock(impl_->session_mutex);
  if (!impl_->session) throw DeviceError("camera '" + impl_->name() + "' is not connected");
  return detail::list_features(impl_->session->device());
}

std::size_t GigeCamera::payload_bytes() const {
  std::lock_guard lock(impl_->session_mutex);
  return impl_->session ? impl_->session->payload_bytes() : 0;
}

int GigeCamera::packet_size() const {
  std::lock_guard lock(impl_->session_mutex);
  return impl_->session ? impl_->session->packet_size() : 0;
}

void GigeCamera::software_trigger() {
  std::lock_guard lock(impl_->session_mutex);
  if (!impl_->session) throw DeviceError("camera '" + impl_->name() + "' is not connected");
  impl_->session->software_trigger();
}

void GigeCamera::Impl::run() {
  auto next_attempt = Clock::now();
  auto last_retry_log = Clock::time_point{};
  while (!stop_requested.load()) {
    if (!session) {
      if (Clock::now() < next_attempt) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      next_attempt = Clock::now() + seconds(config.reconnect_interval_s);
      try {
        auto fresh = std::make_unique<detail::CameraSession>(config);
        fresh->start_acquisition();
        std::lock_guard lock(session_mutex);
        session = std::move(fresh);
        info = session->info();
      } catch (const std::exception& e) {
        spdlog::debug("camera '{}': reopen failed: {}", name(), e.what());
        if (Clock::now() - last_retry_log > kRetryLogPeriod) {
          spdlog::warn("camera '{}': still unreachable, retrying every {} s: {}", name(),
                       config.reconnect_interval_s, e.what());
          last_retry_log = Clock::now();
        }
        continue;
      }
      ++reconnects;
      clock.reset();
      last_buffer = Clock::now();
      spdlog::info("camera '{}': reconnected ({} at {}), streaming again", name(), info.id,
                   info.address);
      publish_statistics(true);
      if (on_connection) on_connection(true, "reconnected");
      continue;
    }

    if (ArvBuffer* buffer = session->pop(kPopTimeoutUs)) {
      last_buffer = Clock::now();
      handle(buffer);
      session->push(buffer);
    }
    publish_statistics(false);

    std::string lost;
    if (session->control_lost()) {
      lost = "control lost (the heartbeat failed or another host took the camera)";
    } else if (Clock::now() - last_buffer > seconds(config.frame_timeout_s)) {
      if (session->free_running()) {
        lost = "no frame for " + std::to_string(config.frame_timeout_s) + " s";
      } else if (!session->answers()) {
        lost = "the camera does not answer";
      } else {
        last_buffer = Clock::now();  // triggered and alive: no frames is fine
      }
    }
    if (!lost.empty()) {
      drop_session(lost);
      next_attempt = Clock::now();
      last_retry_log = Clock::now();
    }
  }
  publish_statistics(true);
}

void GigeCamera::Impl::drop_session(const std::string& reason) {
  spdlog::error("camera '{}': lost: {}; reopening every {} s", name(), reason,
                config.reconnect_interval_s);
  std::unique_ptr<detail::CameraSession> lost;
  {
    std::lock_guard lock(session_mutex);
    past_sessions = past_sessions + session->counters();
    lost = std::move(session);
  }
  publish_statistics(true);
  if (on_connection) on_connection(false, reason);

  lost->mark_lost();
  reap(false);
  auto done = std::make_shared<std::atomic<bool>>(false);
  reapers.push_back({std::thread([lost = std::move(lost), done]() mutable {
                       lost.reset();
                       done->store(true);
                     }),
                     done});
}

void GigeCamera::Impl::reap(bool all) {
  for (auto it = reapers.begin(); it != reapers.end();) {
    if (all || it->done->load()) {
      it->thread.join();
      it = reapers.erase(it);
    } else {
      ++it;
    }
  }
}

void GigeCamera::Impl::handle(ArvBuffer* buffer) {
  // Incomplete frames are counted by Aravis (failures) and never delivered.
  if (arv_buffer_get_status(buffer) != ARV_BUFFER_STATUS_SUCCESS) return;
  if (arv_buffer_get_payload_type(buffer) != ARV_BUFFER_PAYLOAD_TYPE_IMAGE) {
    ++rejected;
    return;
  }
  const auto format = find_pixel_format(arv_buffer_get_image_pixel_format(buffer));
  if (!format) {
    ++rejected;
    if (!warned_format) {
      spdlog::error("camera '{}': pixel format 0x{:08x} is not one camera_gige publishes ({})",
                    name(), arv_buffer_get_image_pixel_format(buffer),
                    supported_pixel_format_names());
      warned_format = true;
    }
    return;
  }
  FrameView frame;
  frame.width = arv_buffer_get_image_width(buffer);
  frame.height = arv_buffer_get_image_height(buffer);
  gint padding_x = 0, padding_y = 0;
  arv_buffer_get_image_padding(buffer, &padding_x, &padding_y);
  const std::size_t row_bytes = static_cast<std::size_t>(frame.width) * format->bytes_per_pixel;
  frame.stride = row_bytes + static_cast<std::size_t>(std::max(padding_x, 0));
  std::size_t size = 0;
  frame.data = static_cast<const std::uint8_t*>(arv_buffer_get_image_data(buffer, &size));
  const std::size_t needed =
      frame.height > 0 ? frame.stride * static_cast<std::size_t>(frame.height - 1) + row_bytes : 0;
  if (frame.data == nullptr || frame.width <= 0 || frame.height <= 0 || size < needed) {
    ++rejected;
    return;
  }
  frame.size = std::min(size, frame.stride * static_cast<std::size_t>(frame.height));
  frame.encoding = format->ros_encoding;
  frame.pixel_format = format->genicam_name;
  frame.frame_id = arv_buffer_get_frame_id(buffer);
  frame.camera_timestamp_ns = static_cast<std::int64_t>(arv_buffer_get_timestamp(buffer));
  const auto received = static_cast<std::int64_t>(arv_buffer_get_system_timestamp(buffer));
  frame.receive_timestamp_ns = received > 0 ? received : system_now_ns();
  if (frame.camera_timestamp_ns == 0) {
    frame.host_timestamp_ns = frame.receive_timestamp_ns;  // a camera without timestamps
  } else {
    // The estimator runs in both modes: with device stamps its minimum is the shortest
    // exposure-to-arrival delay, which tells whether the camera's clock really is ours.
    const std::int64_t estimated =
        clock.to_host(frame.camera_timestamp_ns, frame.receive_timestamp_ns);
    frame.host_timestamp_ns = device_stamps ? frame.camera_timestamp_ns : estimated;
  }
  ++delivered;
  if (!on_frame) return;
  try {
    on_frame(frame);
  } catch (const std::exception& e) {
    spdlog::error("camera '{}': frame callback failed on frame {}: {}", name(), frame.frame_id,
                  e.what());
  }
}

void GigeCamera::Impl::publish_statistics(bool force) {
  const auto now = Clock::now();
  if (!force && now - last_statistics < kStatisticsPeriod) return;
  last_statistics = now;
  const double dt = std::chrono::duration<double>(now - last_fps_time).count();
  if (dt >= 0.5) {
    fps = static_cast<double>(delivered - delivered_at_last_fps) / dt;
    delivered_at_last_fps = delivered;
    last_fps_time = now;
  }
  detail::StreamCounters total = past_sessions;
  if (session) total = total + session->counters();
  std::lock_guard lock(stats_mutex);
  stats.completed = total.completed;
  stats.failed = total.failed;
  stats.underruns = total.underruns;
  stats.resent_packets = total.resent_packets;
  stats.missing_packets = total.missing_packets;
  stats.delivered = delivered;
  stats.rejected = rejected;
  stats.reconnects = reconnects;
  stats.frames_per_second = session ? fps : 0.0;
  stats.connected = session != nullptr;
  stats.has_clock_offset = clock.has_estimate();
  stats.clock_offset_ns = clock.offset_ns();
}

}  // namespace vigor::camera_gige
