// stereo_sim: the fixed stereo rig of the simulated cell. Both cameras expose at the same
// instant (one stamp for the pair, as a hardware trigger gives), render the part and the effector
// from the latest robot/joint_state (RigView), and publish latency_ms later through one
// CameraPublisher each (camera/<name>/frame, /image, /info).
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "vigor/camera_publisher/camera_publisher.hpp"
#include "vigor/runtime/component.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/sim_camera/delay_line.hpp"
#include "vigor/sim_camera/exposure_clock.hpp"
#include "vigor/sim_camera/eye_in_hand_view.hpp"
#include "vigor/sim_camera/joint_inbox.hpp"
#include "vigor/sim_camera/rig_view.hpp"
#include "vigor/sim_camera/world_displacements.hpp"

namespace vigor::sim_camera {
namespace {

using Clock = std::chrono::steady_clock;

struct StereoSimConfig {
  RigViewConfig view;
  std::string joint_state_topic;
  double rate_hz = 0, latency_ms = 0, joint_state_timeout_ms = 0;
  std::vector<double> hidden_patches;
  bool prerender = false;
  double hidden_from_s = 0, hidden_for_s = 0;

  void declare(runtime::Parameters& p) {
    view.declare(p);
    p.declare("topics.joint_state", joint_state_topic, "robot/joint_state",
              "JointState input: the 6 arm joints first");
    p.declare("rate_hz", rate_hz, 25.0, "exposures per second (both cameras at once)",
              {1.0, 100.0});
    p.declare("latency_ms", latency_ms, 0.0,
              "exposure-to-publish latency of both frames (rendering included)", {0.0, 1000.0});
    p.declare("joint_state_timeout_ms", joint_state_timeout_ms, 500.0,
              "a joint state older than this is reported stale (WARNING; frames go on)",
              {1.0, 60000.0});
    p.declare("prerender", prerender, false,
              "render each camera once, at the first joint state, and publish those images at "
              "rate_hz with fresh stamps (loop-rate measurements above what rendering two "
              "cameras allows; the robot must stand still)");
    p.declare("occlusion.patch_ids", hidden_patches, {},
              "patches hidden from both cameras for a while (a cable in the way; empty: none)", 0,
              {1, 64});
    p.declare("occlusion.from_s", hidden_from_s, 0.0,
              "when it disappears, seconds after the first frame", {0.0, 1e6});
    p.declare("occlusion.for_s", hidden_for_s, 0.0, "for how long, s (0: for ever)", {0.0, 1e6});
  }
};

struct Exposure {
  int64_t stamp_ns = 0;
  std::vector<cv::Mat> images;  // one per camera, mono8, continuous
};

class StereoSim {
 public:
  StereoSim(runtime::Context& ctx, const StereoSimConfig& config)
      : ctx_(ctx),
        config_(config),
        view_(RigView::from_config(config.view)),
        world_(view_.camera_names()),
        period_(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / config.rate_hz))),
        latency_(std::chrono::nanoseconds(static_cast<int64_t>(config.latency_ms * 1e6))),
        joints_(config.joint_state_topic),
        joint_sub_(
            ctx.participant(), config.joint_state_topic, runtime::QosKind::kState,
            [this](const msg::JointState& m, const runtime::SampleMeta&) { on_joint_state(m); }),
        delay_line_([this](Exposure& e) {
          try {
            for (std::size_t i = 0; i < e.images.size(); ++i) {
              cameras_[i]->publish(e.stamp_ns, camera_publisher::mono8_pixels(e.images[i]));
            }
          } catch (const std::exception& ex) {
            spdlog::error("stereo_sim: publishing failed: {}", ex.what());
          }
        }) {
    for (std::size_t i = 0; i < view_.camera_count(); ++i) {
      const auto& c = view_.camera(i);
      cameras_.push_back(
          std::make_unique<camera_publisher::CameraPublisher>(ctx.participant(), c.name, c.name));
      cameras_.back()->publish_info(c.intrinsics);
    }
    ctx.health().set(msg::HEALTH_WARNING, "waiting for " + config.joint_state_topic);
    clock_ = std::make_unique<ExposureClock>(
        period_, [this] { expose(); },
        [this](const std::string& what) {
          spdlog::error("stereo_sim: rendering failed: {}", what);
          ctx_.health().set(msg::HEALTH_CRITICAL, "rendering failed: " + what);
        });
    command_sub_ = std::make_unique<runtime::Subscriber<msg::OperatorCommand>>(
        ctx.participant(), "operator/command", runtime::QosKind::kEvent,
        [this](const msg::OperatorCommand& m, const runtime::SampleMeta&) { on_command(m); });
    ctx.every(std::chrono::seconds(1), [this] { report(); });
    const auto& k = view_.camera(0).intrinsics;
    spdlog::info(
        "stereo_sim: {} cameras {}x{} f={} px, baseline {} m at {} m, at {} Hz, latency {} ms",
        view_.camera_count(), k.width, k.height, k.fx, config.view.rig.baseline,
        config.view.rig.distance, config.rate_hz, config.latency_ms);
  }

  ~StereoSim() {
    command_sub_.reset();
    clock_.reset();
    delay_line_.stop();
  }
  StereoSim(const StereoSim&) = delete;
  StereoSim& operator=(const StereoSim&) = delete;

 private:
  // The simulated world changes (OP_SIM_DISPLACE), applied at the next exposure.
  void on_command(const msg::OperatorCommand& m) {
    if (m.action() != msg::OP_SIM_DISPLACE) return;
    const std::string target = m.target().to_string();
    if (!target.empty() && target != ctx_.name()) return;
    const std::string why = world_.post(m.text().to_string(), m.values());
    if (!why.empty()) spdlog::warn("stereo_sim: OP_SIM_DISPLACE refused: {}", why);
  }

  void on_joint_state(const msg::JointState& m) {
    std::vector<std::string> names;
    for (const auto& n : m.name()) names.push_back(n.to_string());
    joints_.put(names, m.position());
  }

  std::set<std::uint32_t> hidden_now(Clock::time_point now) {
    if (config_.hidden_patches.empty()) return {};
    if (!first_exposure_) first_exposure_ = now;
    const double t = std::chrono::duration<double>(now - *first_exposure_).count();
    const bool hidden =
        t >= config_.hidden_from_s &&
        (config_.hidden_for_s <= 0 || t < config_.hidden_from_s + config_.hidden_for_s);
    if (!hidden) return {};
    std::set<std::uint32_t> ids;
    for (double id : config_.hidden_patches) ids.insert(static_cast<std::uint32_t>(id));
    return ids;
  }

  void expose() {
    world_.apply(view_);
    const std::optional<CellJoints> joints = joints_.latest();
    if (!joints) return;
    const kinematics::JointVector* q = &joints->q;
    Exposure e;
    e.stamp_ns = runtime::now_ns();  // one exposure time for the pair
    const auto exposed = Clock::now();
    const auto hidden = hidden_now(exposed);
    if (config_.prerender && !prerendered_.empty()) {
      e.images = prerendered_;  // shared pixels: the publisher only reads them
    } else {
      for (std::size_t i = 0; i < view_.camera_count(); ++i) {
        cv::Mat image = view_.render(i, *q, hidden);
        e.images.push_back(image.isContinuous() ? image : image.clone());
      }
      if (config_.prerender) prerendered_ = e.images;
    }
    const double render_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - exposed).count();
    {
      std::lock_guard lock(stats_mutex_);
      render_ms_sum_ += render_ms;
      ++rendered_;
      patches_hidden_ = hidden.size();
    }
    delay_line_.push(exposed + latency_, std::move(e));
  }

  void report() {
    auto& h = ctx_.health();
    double render_ms = 0;
    std::size_t hidden = 0;
    {
      std::lock_guard lock(stats_mutex_);
      if (rendered_ > 0) render_ms = render_ms_sum_ / static_cast<double>(rendered_);
      render_ms_sum_ = 0;
      rendered_ = 0;
      hidden = patches_hidden_;
    }
    h.set_stat("render_ms", render_ms);  // both cameras
    h.set_stat("latency_ms", config_.latency_ms);
    h.set_stat("patches_hidden", static_cast<double>(hidden));
    h.set_stat("displacements", static_cast<double>(world_.applied()));
    h.set_stat("frames", static_cast<double>(cameras_.front()->counters().frames));
    for (auto& c : cameras_) c->report(h);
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
  const StereoSimConfig& config_;
  RigView view_;  // the render thread's alone after construction
  WorldDisplacements world_;
  const Clock::duration period_, latency_;
  std::vector<std::unique_ptr<camera_publisher::CameraPublisher>> cameras_;
  std::optional<Clock::time_point> first_exposure_;  // render thread only
  std::vector<cv::Mat> prerendered_;                 // render thread only

  JointInbox joints_;

  std::mutex stats_mutex_;
  double render_ms_sum_ = 0;
  uint64_t rendered_ = 0;
  std::size_t patches_hidden_ = 0;

  runtime::Subscriber<msg::JointState> joint_sub_;
  std::unique_ptr<runtime::Subscriber<msg::OperatorCommand>> command_sub_;
  DelayLine<Exposure> delay_line_;
  std::unique_ptr<ExposureClock> clock_;  // last: stopped first
};

}  // namespace
}  // namespace vigor::sim_camera

int main(int argc, char** argv) {
  return vigor::runtime::component_main<vigor::sim_camera::StereoSim,
                                        vigor::sim_camera::StereoSimConfig>(
      argc, argv, "stereo_sim",
      "Simulated fixed stereo rig (paper §3): renders the part and the effector's control patches "
      "in both cameras at one exposure time from robot/joint_state and publishes "
      "camera/<left|right>/frame, /image and /info.");
}
