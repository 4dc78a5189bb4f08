// sim_camera: the eye-in-hand camera of the simulated cell. Renders the part from the latest
// robot/joint_state at exposure time (FK -> flange -> camera, vigor_sim_camera), stamps the frame
// with the exposure time and publishes it latency_ms later through the CameraPublisher
// (camera/<id>/frame, /image, /info).
#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "vigor/camera_publisher/camera_publisher.hpp"
#include "vigor/runtime/component.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/sim_camera/delay_line.hpp"
#include "vigor/sim_camera/exposure_clock.hpp"
#include "vigor/sim_camera/joint_inbox.hpp"
#include "vigor/sim_camera/eye_in_hand_view.hpp"

namespace vigor::sim_camera {
namespace {

using Clock = std::chrono::steady_clock;

struct SimCameraConfig {
  CellViewConfig view;
  std::string camera_id, frame_id, joint_state_topic;
  double rate_hz = 0, latency_ms = 0, joint_state_timeout_ms = 0;

  void declare(runtime::Parameters& p) {
    view.declare(p);
    p.declare("camera_id", camera_id, "cam0",
              "<id> of the topics camera/<id>/frame, camera/<id>/image, camera/<id>/info");
    p.declare("frame_id", frame_id, "camera",
              "frame id of the images (the camera's optical frame)");
    p.declare("topics.joint_state", joint_state_topic, "robot/joint_state",
              "JointState input: 6 arm joints, then the turntable (by name 'turntable', else 7th)");
    p.declare("rate_hz", rate_hz, 25.0, "frame rate (exposures per second)", {1.0, 100.0});
    p.declare("latency_ms", latency_ms, 0.0,
              "exposure-to-publish latency: a frame stamped with its exposure time is published "
              "this long after it (rendering included)",
              {0.0, 1000.0});
    p.declare("joint_state_timeout_ms", joint_state_timeout_ms, 500.0,
              "a joint state older than this is reported stale (WARNING; frames go on)",
              {1.0, 60000.0});
  }
};

struct Exposure {
  int64_t stamp_ns = 0;
  cv::Mat image;  // mono8, continuous
};


class SimCamera {
 public:
  SimCamera(runtime::Context& ctx, const SimCameraConfig& config)
      : ctx_(ctx),
        config_(config),
        view_(EyeInHandView::from_config(config.view)),
        period_(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / config.rate_hz))),
        latency_(std::chrono::nanoseconds(static_cast<int64_t>(config.latency_ms * 1e6))),
        camera_(ctx.participant(), config.camera_id, config.frame_id),
        joints_(config.joint_state_topic),
        joint_sub_(
            ctx.participant(), config.joint_state_topic, runtime::QosKind::kState,
            [this](const msg::JointState& m, const runtime::SampleMeta&) { on_joint_state(m); }),
        delay_line_([this](Exposure& e) {
          try {
            publish(e);
          } catch (const std::exception& ex) {
            spdlog::error("sim_camera: publishing failed: {}", ex.what());
          }
        }) {
    camera_.publish_info(view_.camera().intrinsics());
    ctx.health().set(msg::HEALTH_WARNING, "waiting for " + config.joint_state_topic);
    last_report_ = Clock::now();
    clock_ = std::make_unique<ExposureClock>(period_, [this] { expose(); },
                                             [this](const std::string& what) {
                                               spdlog::error("sim_camera: rendering failed: {}", what);
                                               ctx_.health().set(msg::HEALTH_CRITICAL,
                                                                 "rendering failed: " + what);
                                             });
    ctx.every(std::chrono::seconds(1), [this] { report(); });
    const auto& k = view_.camera().intrinsics();
    spdlog::info("sim_camera: {}x{} at {} Hz, latency {} ms, on camera/{}/{{frame,image,info}}",
                 k.width, k.height, config.rate_hz, config.latency_ms, config.camera_id);
  }

  ~SimCamera() {
    clock_.reset();
    delay_line_.stop();
  }
  SimCamera(const SimCamera&) = delete;
  SimCamera& operator=(const SimCamera&) = delete;

 private:
  void on_joint_state(const msg::JointState& m) {
    std::vector<std::string> names;
    names.reserve(m.name().size());
    for (const auto& n : m.name()) names.push_back(n.to_string());
    joints_.put(names, m.position());
  }

  void expose() {
    const std::optional<CellJoints> joints = joints_.latest();
    if (!joints) return;  // no joint state yet: no image
    Exposure e;
    // Stamp first: publishing at exposed + latency is then never less than latency after it.
    e.stamp_ns = runtime::now_ns();
    const auto exposed = Clock::now();
    e.image = view_.render(joints->q,
                           joints->turntable_angle.value_or(config_.view.cell.turntable_angle));
    if (!e.image.isContinuous()) e.image = e.image.clone();
    const double render_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - exposed).count();
    {
      std::lock_guard lock(stats_mutex_);
      render_ms_sum_ += render_ms;
      ++rendered_;
    }
    delay_line_.push(exposed + latency_, std::move(e));
  }

  // On the delay line's thread, latency_ after the exposure.
  void publish(Exposure& e) { camera_.publish(e.stamp_ns, camera_publisher::mono8_pixels(e.image)); }

  void report() {
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last_report_).count();
    last_report_ = now;
    // Every exposure handed to the camera publisher, whether a loan was free or not.
    const uint64_t frames = camera_.counters().frames;
    double render_ms = 0;
    {
      std::lock_guard lock(stats_mutex_);
      if (rendered_ > 0) render_ms = render_ms_sum_ / static_cast<double>(rendered_);
      render_ms_sum_ = 0;
      rendered_ = 0;
    }
    auto& h = ctx_.health();
    h.set_stat("fps", dt > 0 ? static_cast<double>(frames - frames_at_report_) / dt : 0.0);
    h.set_stat("render_ms", render_ms);
    camera_.report(h);
    h.set_stat("latency_ms", config_.latency_ms);
    frames_at_report_ = frames;

    const JointInbox::Status joints = joints_.status();
    h.set_stat("rejected_joint_states", static_cast<double>(joints.rejected));
    const double age_ms = joints.age_ms;
    if (!joints.have) {
      h.set(msg::HEALTH_WARNING, "waiting for " + config_.joint_state_topic);
    } else if (age_ms > config_.joint_state_timeout_ms) {
      h.set(msg::HEALTH_WARNING, config_.joint_state_topic + " stale: last one " +
                                     std::to_string(static_cast<int>(age_ms)) + " ms ago");
    } else {
      h.set(msg::HEALTH_OK, "rendering");
    }
  }

  runtime::Context& ctx_;
  const SimCameraConfig& config_;
  EyeInHandView view_;  // the render thread's alone after construction
  const Clock::duration period_;
  const Clock::duration latency_;

  camera_publisher::CameraPublisher camera_;  // the delay line's thread publishes, report() reads

  JointInbox joints_;

  std::mutex stats_mutex_;
  double render_ms_sum_ = 0;
  uint64_t rendered_ = 0;
  uint64_t frames_at_report_ = 0;
  Clock::time_point last_report_;

  runtime::Subscriber<msg::JointState> joint_sub_;
  DelayLine<Exposure> delay_line_;
  std::unique_ptr<ExposureClock> clock_;  // last: stopped first
};

}  // namespace
}  // namespace vigor::sim_camera

int main(int argc, char** argv) {
  return vigor::runtime::component_main<vigor::sim_camera::SimCamera, vigor::sim_camera::SimCameraConfig>(
      argc, argv, "sim_camera",
      "Simulated eye-in-hand camera: renders the part from robot/joint_state and publishes "
      "camera/<id>/frame, /image and /info with a configurable rate and latency.");
}
