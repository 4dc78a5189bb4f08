// pose_servo: TrackedPose in, the camera's velocity screw out (paper §2.4), taught by showing.
#include <spdlog/spdlog.h>

#include <mutex>
#include <optional>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/msg_convert/convert.hpp"
#include "vigor/pose_servo/pose_servo_law.hpp"
#include "vigor/pose_servo/taught_target.hpp"
#include "vigor/pose_servo/teach_window.hpp"
#include "vigor/runtime/component.hpp"
#include "vigor/runtime/joint_state_echo.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"

namespace vigor::pose_servo {
namespace {

struct PoseServoConfig {
  std::string pose_topic, screw_topic, command_topic, joint_state_topic;
  std::string target_file, model_file, camera_info_file;
  std::vector<double> camera_from_flange;
  double pose_timeout_ms = 0, screw_deadline_ms = 0, idle_rate_hz = 0;
  PoseServoGains gains;
  TeachWindowConfig teach;
  double teach_max_rms_mm = 0, teach_max_rms_deg = 0;

  void declare(runtime::Parameters& p) {
    p.declare("pose_topic", pose_topic, "tracker/pose", "TrackedPose input");
    p.declare("screw_topic", screw_topic, "robot/cmd_screw", "VelocityScrew output");
    p.declare("command_topic", command_topic, "operator/command", "OperatorCommand input (TEACH)");
    p.declare("joint_state_topic", joint_state_topic, "robot/joint_state",
              "JointState input: each screw echoes the newest stamp (the gateway's round trip)");
    p.declare("target_file", target_file, "pose_servo_target.yaml",
              "Where the taught target E_t is stored and reloaded from");
    p.declare("model_file", model_file, "",
              "CAD model the tracker uses (its hash guards the target)");
    p.declare("camera_info_file", camera_info_file, "",
              "camera file (ROS camera_info YAML or OpenCV calibration file; guards the target)");
    p.declare("calibration.camera_from_flange", camera_from_flange, {0, 0, 0, 0, 0, 0},
              "Calibrated camera -> end-effector transform tx ty tz rx ry rz (guards the target)", 6);
    p.declare("pose_timeout_ms", pose_timeout_ms, 200.0,
              "A pose older than this stops the servo (zero screw)", {1.0, 10000.0});
    p.declare("screw_deadline_ms", screw_deadline_ms, 100.0,
              "DDS deadline offered on the screw topic", {1.0, 10000.0});
    p.declare("idle_rate_hz", idle_rate_hz, 50.0,
              "Rate of zero screws while there is no usable pose", {1.0, 1000.0});
    p.declare("gain.near", gains.gain_near, 1.0, "Gain near the goal, 1/s", {0.01, 20.0});
    p.declare("gain.far", gains.gain_far, 2.0, "Gain far from the goal, 1/s", {0.01, 20.0});
    p.declare("gain.error_knee", gains.error_knee, 1.0,
              "Normalised error where the gain is 63 % of the way from near to far", {1e-6, 1e6});
    p.declare("gain.translation_scale_m", gains.translation_scale_m, 0.01,
              "Translation error counted as 1 in the normalised error", {1e-6, 10.0});
    p.declare("gain.rotation_scale_rad", gains.rotation_scale_rad, 0.0872664626,
              "Rotation error counted as 1 in the normalised error", {1e-6, 3.2});
    p.declare("max_linear_m_s", gains.max_linear_m_s, 0.10, "Velocity clamp, m/s", {0.0, 2.0});
    p.declare("max_angular_rad_s", gains.max_angular_rad_s, 0.35, "Velocity clamp, rad/s",
              {0.0, 6.3});
    p.declare("converged.translation_m", gains.converged_translation_m, 0.0001,
              "Converged below this translation error", {0.0, 1.0});
    p.declare("converged.rotation_rad", gains.converged_rotation_rad, 0.000872664626,
              "Converged below this rotation error", {0.0, 3.2});
    p.declare("teach.window_frames", teach.frames, 50,
              "TEACH stores the mean of the last this many TRACKING poses", {1, 10000});
    p.declare("teach.min_frames", teach.min_frames, 10,
              "TEACH is refused with fewer TRACKING poses since tracking (re)started", {1, 10000});
    p.declare("teach.max_rms_mm", teach_max_rms_mm, 0.5,
              "TEACH is refused while the window's poses spread more (the robot moves)",
              {1e-6, 1000.0});
    p.declare("teach.max_rms_deg", teach_max_rms_deg, 0.1, "Same for the rotation", {1e-6, 180.0});
  }
  TeachWindowConfig teach_window() const {
    TeachWindowConfig c = teach;
    c.max_rms_translation_m = teach_max_rms_mm * 1e-3;
    c.max_rms_rotation_rad = teach_max_rms_deg * M_PI / 180.0;
    return c;
  }
};

class PoseServo {
 public:
  PoseServo(runtime::Context& ctx, const PoseServoConfig& config)
      : ctx_(ctx),
        config_(config),
        dependencies_(current_dependencies(config)),
        teach_window_(config.teach_window()),
        screw_pub_(ctx.participant(), config.screw_topic, runtime::QosKind::kCommand,
                   std::chrono::milliseconds(static_cast<int>(config.screw_deadline_ms))),
        joint_echo_(ctx.participant(), config.joint_state_topic),
        pose_sub_(ctx.participant(), config.pose_topic, runtime::QosKind::kState,
                  [this](const msg::TrackedPose& m, const runtime::SampleMeta&) { on_pose(m); }),
        command_sub_(
            ctx.participant(), config.command_topic, runtime::QosKind::kEvent,
            [this](const msg::OperatorCommand& m, const runtime::SampleMeta&) { on_command(m); }) {
    ctx.health().set_stat("has_target", 0);
    load_target();
    ctx.every(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / config.idle_rate_hz)),
              [this] { on_idle_tick(); });
  }

 private:
  static TargetDependencies current_dependencies(const PoseServoConfig& c) {
    TargetDependencies d;
    d.model_hash = c.model_file.empty() ? "" : file_hash(c.model_file);
    if (!c.camera_info_file.empty()) {
      const auto k = geometry::load_camera_info_yaml(c.camera_info_file);
      d.intrinsics = {k.fx, k.fy, k.skew, k.cx, k.cy, double(k.width), double(k.height)};
      d.intrinsics.insert(d.intrinsics.end(), k.distortion.begin(), k.distortion.end());
    }
    d.camera_from_flange = c.camera_from_flange;
    return d;
  }

  void load_target() {
    const auto saved = load_target_file();
    if (!saved) {
      ctx_.health().set(msg::HEALTH_WARNING, "no target taught yet (send TEACH)");
      return;
    }
    const std::string mismatch = dependency_mismatch(saved->dependencies, dependencies_);
    if (!mismatch.empty()) {
      spdlog::error("refusing the target in {}: {}; teach again", config_.target_file, mismatch);
      ctx_.health().set(msg::HEALTH_WARNING, "target refused: " + mismatch);
      return;
    }
    std::lock_guard lock(mutex_);
    target_ = saved->camera_from_object;
    ctx_.health().set_stat("has_target", 1);
    spdlog::info("target loaded from {}", config_.target_file);
    ctx_.health().set(msg::HEALTH_OK, "target loaded");
  }

  std::optional<TaughtTarget> load_target_file() {
    try {
      return pose_servo::load_target(config_.target_file);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return std::nullopt;
    }
  }

  void on_pose(const msg::TrackedPose& m) {
    std::string why;
    std::optional<Eigen::Isometry3d> pose;
    if (m.status() == msg::TRACKING_OK) pose = msg_convert::pose_of(m, &why);
    std::lock_guard lock(mutex_);
    last_pose_rx_ns_ = runtime::monotonic_ns();
    if (!pose) {
      last_good_.reset();
      teach_window_.clear();
      publish_zero(m, m.status() == msg::TRACKING_OK
                          ? "invalid pose: " + why
                          : "tracker not tracking: " + m.reason().to_string());
      return;
    }
    last_good_ = *pose;
    teach_window_.add(*pose);
    if (!target_) {
      publish_zero(m, "no target taught");
      return;
    }
    const ServoCommand c = compute_command(*pose, *target_, config_.gains);
    publish(m, c.twist);
    auto& h = ctx_.health();
    h.set_stat("error_mm", c.error.translation_m() * 1e3);
    h.set_stat("error_deg", c.error.rotation_rad() * 180.0 / M_PI);
    h.set_stat("converged", c.converged ? 1 : 0);
    h.set_stat("gain", c.gain);
    h.set_stat("saturated", c.saturated ? 1 : 0);
    h.set(msg::HEALTH_OK, c.converged ? "converged" : "servoing");
  }

  void on_command(const msg::OperatorCommand& m) {
    const std::string target = m.target().to_string();
    if (!target.empty() && target != ctx_.name()) return;
    if (m.action() != msg::OP_TEACH && m.action() != msg::OP_STOP) return;
    std::lock_guard lock(mutex_);
    if (m.action() == msg::OP_STOP) {
      spdlog::warn("STOP from {}: zero screws until a new pose arrives", m.issuer().to_string());
      last_good_.reset();
      teach_window_.clear();
      return;
    }
    const bool fresh = last_pose_rx_ns_ > 0 &&
                       runtime::monotonic_ns() - last_pose_rx_ns_ < config_.pose_timeout_ms * 1e6;
    if (!last_good_ || !fresh) {
      spdlog::error("TEACH refused: no fresh TRACKING pose");
      ctx_.health().set(msg::HEALTH_WARNING, "TEACH refused: no fresh tracking pose");
      return;
    }
    const TeachOutcome taught = teach_window_.teach();
    if (!taught.target) {
      spdlog::error("TEACH refused: {}", taught.refusal);
      ctx_.health().set(msg::HEALTH_WARNING, "TEACH refused: " + taught.refusal);
      return;
    }
    TaughtTarget t;
    t.camera_from_object = *taught.target;
    t.dependencies = dependencies_;
    t.taught_at_ns = runtime::now_ns();
    try {
      save_target(config_.target_file, t);
    } catch (const std::exception& e) {
      spdlog::error("TEACH failed: {}", e.what());
      ctx_.health().set(msg::HEALTH_WARNING, std::string("TEACH failed: ") + e.what());
      return;
    }
    target_ = t.camera_from_object;
    ctx_.health().set_stat("has_target", 1);
    ctx_.health().beat();
    spdlog::info("target taught (mean of {} poses, rms {:.4f} mm, {:.4f} deg) and saved to {}",
                 taught.frames, taught.spread.rms_translation_m * 1e3,
                 taught.spread.rms_rotation_rad * 180.0 / M_PI, config_.target_file);
    ctx_.health().set(msg::HEALTH_OK, "target taught");
  }

  // Keeps the gateway fed between poses: the last screw again while its pose is fresh, zero once
  // it is older than pose_timeout_ms. The gateway's deadline then watches this process (and the
  // link), and this process watches the tracker.
  void on_idle_tick() {
    std::lock_guard lock(mutex_);
    const int64_t age_ns = runtime::monotonic_ns() - last_pose_rx_ns_;
    if (last_pose_rx_ns_ == 0 || age_ns > config_.pose_timeout_ms * 1e6) {
      last_good_.reset();
      teach_window_.clear();
      last_twist_.setZero();
      msg::TrackedPose none;
      publish_zero(none, "no pose for " + std::to_string(age_ns / 1000000) + " ms");
      return;
    }
    publish(last_source_, last_twist_);
  }

  void publish_zero(const msg::TrackedPose& source, const std::string& why) {
    publish(source, geometry::Vector6d::Zero());
    ctx_.health().set_stat("converged", 0);
    ctx_.health().set(msg::HEALTH_WARNING, "zero screw: " + why);
  }

  void publish(const msg::TrackedPose& source, const geometry::Vector6d& twist) {
    if (&source != &last_source_) {
      last_source_ = source;
      last_twist_ = twist;
    }
    msg::VelocityScrew s;
    s.header().stamp_ns(runtime::now_ns());
    s.header().frame_id("camera");
    s.header().seq(++seq_);
    s.source_image_stamp_ns(source.header().stamp_ns());
    s.source_image_seq(source.image_seq());
    s.joint_state_stamp_ns(joint_echo_.stamp_ns());
    msg_convert::set_twist(s, twist);
    screw_pub_.publish(s);
  }

  runtime::Context& ctx_;
  const PoseServoConfig& config_;
  TargetDependencies dependencies_;
  TeachWindow teach_window_;  // guarded by mutex_
  runtime::Publisher<msg::VelocityScrew> screw_pub_;
  runtime::JointStateEcho joint_echo_;
  std::mutex mutex_;
  std::optional<Eigen::Isometry3d> target_;
  std::optional<Eigen::Isometry3d> last_good_;
  int64_t last_pose_rx_ns_ = 0;
  uint64_t seq_ = 0;
  msg::TrackedPose last_source_;  // the pose the last screw was computed from
  geometry::Vector6d last_twist_ = geometry::Vector6d::Zero();
  runtime::Subscriber<msg::TrackedPose> pose_sub_;
  runtime::Subscriber<msg::OperatorCommand> command_sub_;
};

}  // namespace
}  // namespace vigor::pose_servo

int main(int argc, char** argv) {
  return vigor::runtime::component_main<vigor::pose_servo::PoseServo, vigor::pose_servo::PoseServoConfig>(
      argc, argv, "pose_servo",
      "Eye-in-hand pose servo (paper §2.4): TrackedPose in, camera velocity screw out; TEACH "
      "stores the current pose as the target.");
}
