// ibvs_servo: the fixed-stereo image-based servo of paper §3.2. markers/<camera>/points in (both
// cameras, paired by stamp), the goal image points (taught here by TEACH, a registered position
// as in §4.1, or from goal/<camera>/points), the screw [V_R Omega_R] in the base frame out on
// robot/cmd_screw (frame id "base").
//
// Policy when patches go missing: the law runs on whatever rows remain while at least
// `min_patches` patches have a goal, a depth and an image in some camera (health says
// "degraded"); below that, and when the points or the goal are stale, the screw is zero.
#include <spdlog/spdlog.h>

#include <cmath>
#include <mutex>
#include <optional>

#include "vigor/ibvs_servo/image_goal.hpp"
#include "vigor/ibvs_servo/patch_points.hpp"
#include "vigor/ibvs_servo/stereo_ibvs_law.hpp"
#include "vigor/msg_convert/convert.hpp"
#include "vigor/runtime/atomic_file.hpp"
#include "vigor/runtime/component.hpp"
#include "vigor/runtime/joint_state_echo.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/stereo/rig_calibration.hpp"
#include "vigor/stereo/stamp_pairer.hpp"

namespace vigor::ibvs_servo {
namespace {

struct IbvsServoConfig {
  std::string calibration_file, patches_file, camera_names, goal_source, goal_file, screw_topic,
      command_topic, joint_state_topic;
  IbvsGains gains;
  int min_patches = 3, teach_frames = 10;
  double pair_tolerance_ms = 1, pair_wait_ms = 0, points_timeout_ms = 0, idle_rate_hz = 0,
         screw_deadline_ms = 0, goal_max_age_s = 0, teach_max_spread_px = 0;

  void declare(runtime::Parameters& p) {
    p.declare("calibration_file", calibration_file, "",
              "rig calibration (vigor calibrate-rig): what the servo believes about the cameras");
    p.declare("patches_file", patches_file, "", "the effector's control patches (layout file)");
    p.declare("cameras", camera_names, "left,right",
              "cameras whose markers/<name>/points are servoed on, comma-separated (one: a "
              "monocular servo)");
    p.declare("goal.source", goal_source, "taught",
              "taught: TEACH registers the current image points (kept in goal.file, published on "
              "goal/<camera>/points); topic: goal/<camera>/points from another process",
              {"taught", "topic"});
    p.declare("goal.file", goal_file, "ibvs_goal.yaml", "where the taught goal is kept");
    p.declare("goal.max_age_s", goal_max_age_s, 0.0,
              "goal.source=topic: a goal older than this is stale (zero screw; 0: never)",
              {0.0, 1e6});
    p.declare("screw_topic", screw_topic, "robot/cmd_screw", "VelocityScrew output");
    p.declare("command_topic", command_topic, "operator/command", "OperatorCommand input (TEACH)");
    p.declare("joint_state_topic", joint_state_topic, "robot/joint_state",
              "JointState input: each screw echoes the newest stamp (the gateway's round trip)");
    p.declare("pair.tolerance_ms", pair_tolerance_ms, 1.0,
              "two cameras' samples within this are one exposure", {0.0, 1000.0});
    p.declare("pair.wait_ms", pair_wait_ms, 30.0,
              "a sample without its partner after this is servoed on alone (counted as unpaired)",
              {0.0, 10000.0});
    p.declare("points_timeout_ms", points_timeout_ms, 200.0,
              "no image points for this long: zero screw", {1.0, 10000.0});
    p.declare("idle_rate_hz", idle_rate_hz, 50.0, "rate of zero screws while there is nothing to do",
              {1.0, 1000.0});
    p.declare("screw_deadline_ms", screw_deadline_ms, 100.0, "DDS deadline offered on the screw topic",
              {1.0, 10000.0});
    p.declare("min_patches", min_patches, 3,
              "fewer patches with a goal, a depth and an image than this: zero screw", {3, 64});
    p.declare("gain.near", gains.gain_near, 1.0, "gain at the goal, 1/s", {0.01, 20.0});
    p.declare("gain.far", gains.gain_far, 2.0, "gain far from the goal, 1/s", {0.01, 20.0});
    p.declare("gain.error_knee_px", gains.error_knee_px, 20.0,
              "rms image error where the gain is 63 % of the way from near to far", {1e-3, 1e6});
    p.declare("max_linear_m_s", gains.max_linear_m_s, 0.05,
              "clamp on the patches' centre speed (the screw scaled as a whole), m/s", {0.0, 2.0});
    p.declare("max_angular_rad_s", gains.max_angular_rad_s, 0.15, "clamp on the turn rate, rad/s",
              {0.0, 6.3});
    p.declare("converged_px", gains.converged_px, 0.05,
              "rms image error under which the servo reports converged", {0.0, 1000.0});
    p.declare("teach.frames", teach_frames, 10, "TEACH averages this many paired samples",
              {1, 1000});
    p.declare("teach.max_spread_px", teach_max_spread_px, 0.3,
              "TEACH is refused while a patch moves more than this over the window (the robot "
              "moves)",
              {0.0, 100.0});
  }
};



struct PointsSample {
  std::int64_t stamp_ns = 0;
  std::uint64_t image_seq = 0;
  PixelMap valid;  // detected (distorted) pixels
};

class IbvsServo {
 public:
  IbvsServo(runtime::Context& ctx, const IbvsServoConfig& config)
      : ctx_(ctx),
        config_(config),
        layout_(load_layout(config)),
        screw_pub_(ctx.participant(), config.screw_topic, runtime::QosKind::kCommand,
                   std::chrono::milliseconds(static_cast<int>(config.screw_deadline_ms))),
        joint_echo_(ctx.participant(), config.joint_state_topic),
        pairer_(stereo::camera_names(config.camera_names).size(),
                static_cast<std::int64_t>(config.pair_tolerance_ms * 1e6),
                static_cast<std::int64_t>(config.pair_wait_ms * 1e6)) {
    if (config.calibration_file.empty()) throw runtime::ConfigError("calibration_file: required");
    const stereo::RigCalibration rig = stereo::load_rig_calibration(config.calibration_file);
    calibration_hash_ = runtime::file_hash(config.calibration_file);
    gains_ = config.gains;
    gains_.min_points = static_cast<std::size_t>(config.min_patches);
    for (const auto& name : stereo::camera_names(config.camera_names)) {
      const stereo::CameraCalibration* c = rig.find(name);
      if (!c) {
        throw runtime::ConfigError("cameras: '" + name + "' is not in " + config.calibration_file);
      }
      auto cam = std::make_unique<Camera>(name, *c);
      cameras_.push_back(std::move(cam));
    }
    if (cameras_.empty()) throw runtime::ConfigError("cameras: no camera named");
    for (std::size_t i = 0; i < cameras_.size(); ++i) {
      Camera& cam = *cameras_[i];
      cam.points_sub = std::make_unique<runtime::Subscriber<msg::ImagePoints>>(
          ctx.participant(), "markers/" + cam.name + "/points", runtime::QosKind::kState,
          [this, i](const msg::ImagePoints& m, const runtime::SampleMeta&) { on_points(i, m); });
      if (config.goal_source == "taught") {
        cam.goal_pub = std::make_unique<runtime::Publisher<msg::ImagePoints>>(
            ctx.participant(), "goal/" + cam.name + "/points", runtime::QosKind::kLatched);
      } else {
        cam.goal_sub = std::make_unique<runtime::Subscriber<msg::ImagePoints>>(
            ctx.participant(), "goal/" + cam.name + "/points", runtime::QosKind::kLatched,
            [this, i](const msg::ImagePoints& m, const runtime::SampleMeta&) { on_goal(i, m); });
      }
    }
    command_sub_ = std::make_unique<runtime::Subscriber<msg::OperatorCommand>>(
        ctx.participant(), config.command_topic, runtime::QosKind::kEvent,
        [this](const msg::OperatorCommand& m, const runtime::SampleMeta&) { on_command(m); });
    ctx.health().set_stat("has_goal", 0);
    if (config.goal_source == "taught") load_goal();
    ctx.every(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / config.idle_rate_hz)),
              [this] { on_idle_tick(); });
    spdlog::info("ibvs_servo: cameras {}, {} patches, goal from {}", config.camera_names,
                 layout_.size(), config.goal_source == "taught" ? config.goal_file : "goal/*/points");
  }

 public:
  // The subscriptions go first: none of their callbacks may run into members being destroyed.
  ~IbvsServo() {
    command_sub_.reset();
    for (auto& cam : cameras_) {
      cam->points_sub.reset();
      cam->goal_sub.reset();
    }
  }
  IbvsServo(const IbvsServo&) = delete;
  IbvsServo& operator=(const IbvsServo&) = delete;

 private:
  struct Camera {
    Camera(std::string n, const stereo::CameraCalibration& c)
        : name(std::move(n)), calibration(c), model(c.intrinsics) {}
    std::string name;
    stereo::CameraCalibration calibration;
    geometry::CameraModel model;
    std::optional<PixelMap> goal;           // detected pixels
    std::int64_t goal_stamp_ns = 0;
    std::unique_ptr<runtime::Subscriber<msg::ImagePoints>> points_sub, goal_sub;
    std::unique_ptr<runtime::Publisher<msg::ImagePoints>> goal_pub;
  };

  static stereo::PatchLayout load_layout(const IbvsServoConfig& c) {
    if (c.patches_file.empty()) throw runtime::ConfigError("patches_file: required");
    return stereo::load_patch_layout(c.patches_file);
  }

  void load_goal() {
    ImageGoal goal;
    try {
      goal = load_image_goal(config_.goal_file);
    } catch (const std::exception& e) {
      spdlog::warn("no goal yet ({}); send TEACH", e.what());
      ctx_.health().set(msg::HEALTH_WARNING, "no goal taught yet (send TEACH)");
      return;
    }
    if (goal.calibration_hash != calibration_hash_) {
      spdlog::error("refusing the goal in {}: taught with another rig calibration; teach again",
                    config_.goal_file);
      ctx_.health().set(msg::HEALTH_WARNING, "goal refused: taught with another calibration");
      return;
    }
    std::lock_guard lock(mutex_);
    for (auto& cam : cameras_) {
      const auto it = goal.cameras.find(cam->name);
      if (it == goal.cameras.end()) {
        spdlog::error("refusing the goal in {}: no points for camera {}", config_.goal_file, cam->name);
        return;
      }
    }
    for (auto& cam : cameras_) cam->goal = goal.cameras.at(cam->name);
    publish_goals(goal.taught_at_ns);
    ctx_.health().set_stat("has_goal", 1);
    spdlog::info("goal loaded from {}", config_.goal_file);
  }

  void publish_goals(std::int64_t stamp_ns) {
    for (auto& cam : cameras_) {
      if (!cam->goal_pub || !cam->goal) continue;
      msg::ImagePoints m;
      m.header().stamp_ns(stamp_ns);
      m.header().frame_id(cam->name);
      m.header().seq(++goal_seq_);
      m.camera_id(cam->name);
      for (const auto& [id, px] : *cam->goal) {
        msg::ImagePoint p;
        p.id(id);
        p.u(px.x());
        p.v(px.y());
        p.valid(true);
        m.points().push_back(p);
      }
      cam->goal_pub->publish(m);
      cam->goal_stamp_ns = stamp_ns;
    }
  }

  static std::optional<PointsSample> sample_of(const msg::ImagePoints& m, std::string* why) {
    PointsSample s;
    s.stamp_ns = m.header().stamp_ns();
    s.image_seq = m.image_seq();
    for (const auto& p : m.points()) {
      if (!p.valid()) continue;
      if (!std::isfinite(p.u()) || !std::isfinite(p.v())) {
        *why = "point " + std::to_string(p.id()) + " is not finite";
        return std::nullopt;
      }
      if (!s.valid.emplace(p.id(), Eigen::Vector2d(p.u(), p.v())).second) {
        *why = "point id " + std::to_string(p.id()) + " twice";
        return std::nullopt;
      }
    }
    return s;
  }

  void on_goal(std::size_t i, const msg::ImagePoints& m) {
    std::string why;
    auto s = sample_of(m, &why);
    std::lock_guard lock(mutex_);
    if (!s) {
      spdlog::warn("goal/{}/points refused: {}", cameras_[i]->name, why);
      return;
    }
    cameras_[i]->goal = s->valid;
    cameras_[i]->goal_stamp_ns = s->stamp_ns;
    // An empty goal is a withdrawn one (goal_transfer: the workpiece moved): nothing to servo to.
    bool all = true;
    for (const auto& cam : cameras_) all = all && cam->goal && !cam->goal->empty();
    ctx_.health().set_stat("has_goal", all ? 1 : 0);
  }

  void on_points(std::size_t i, const msg::ImagePoints& m) {
    std::string why;
    auto s = sample_of(m, &why);
    std::lock_guard lock(mutex_);
    if (!s) {
      spdlog::warn("markers/{}/points refused: {}", cameras_[i]->name, why);
      return;
    }
    const std::int64_t now = runtime::monotonic_ns();
    last_points_rx_ns_ = now;
    for (auto& ready : pairer_.push(i, s->stamp_ns, *s, now)) servo(ready);
  }

  void servo(const stereo::StampPairer<PointsSample>::Ready& ready) {
    // Teach window: paired sets with every patch in every camera.
    if (ready.paired) {
      bool complete = true;
      for (const auto& s : ready.samples) complete = complete && s->valid.size() == layout_.size();
      if (complete) {
        std::vector<PixelMap> set;
        for (const auto& s : ready.samples) set.push_back(s->valid);
        teach_window_.push_back(set);
        if (teach_window_.size() > static_cast<std::size_t>(config_.teach_frames)) {
          teach_window_.erase(teach_window_.begin());
        }
      } else {
        teach_window_.clear();
      }
    }
    std::vector<CameraPatches> seen;
    std::vector<CameraFeatures> features;
    std::size_t cameras_used = 0;
    bool goal_stale = false;
    for (std::size_t i = 0; i < cameras_.size(); ++i) {
      const Camera& cam = *cameras_[i];
      if (!ready.samples[i]) continue;
      ++cameras_used;
      seen.push_back({&cam.model, cam.calibration.camera_from_base(), ready.samples[i]->valid});
      if (!cam.goal) continue;
      if (config_.goal_source == "topic" && config_.goal_max_age_s > 0 &&
          runtime::now_ns() - cam.goal_stamp_ns > config_.goal_max_age_s * 1e9) {
        goal_stale = true;
        continue;
      }
      features.push_back(camera_features(cam.calibration.camera_from_base(), cam.model,
                                         ready.samples[i]->valid, *cam.goal));
    }
    const PatchPoints points = locate_patches(seen, layout_, last_flange_);
    if (points.base_from_flange) last_flange_ = points.base_from_flange;
    source_stamp_ns_ = ready.stamp_ns;
    auto& h = ctx_.health();
    h.set_stat("cameras_used", static_cast<double>(cameras_used));
    h.set_stat("paired", static_cast<double>(pairer_.paired()));
    h.set_stat("unpaired", static_cast<double>(pairer_.unpaired()));
    if (features.empty()) {
      publish_zero(goal_stale ? "goal stale" : "no goal (send TEACH)");
      return;
    }
    if (points.in_base.empty()) {
      publish_zero("the patches cannot be located in 3-D");
      return;
    }
    const IbvsCommand c = compute_ibvs_command(features, points.in_base, gains_);
    if (!c.refusal.empty()) {
      publish_zero(c.refusal);
      return;
    }
    last_screw_ = c.screw;
    publish(c.screw);
    h.set_stat("error_rms_px", c.error_rms_px);
    h.set_stat("error_max_px", c.error_max_px);
    h.set_stat("patches_used", static_cast<double>(c.patches_used));
    h.set_stat("rows", static_cast<double>(c.rows));
    h.set_stat("gain", c.gain);
    h.set_stat("saturated", c.saturated ? 1 : 0);
    h.set_stat("converged", c.converged ? 1 : 0);
    h.set_stat("depth_stereo", points.method == "stereo" ? 1 : 0);
    const bool degraded = c.patches_used < layout_.size() || cameras_used < cameras_.size();
    h.set_stat("degraded", degraded ? 1 : 0);
    h.set(degraded ? msg::HEALTH_WARNING : msg::HEALTH_OK,
          std::string(c.converged ? "converged" : "servoing") +
              (degraded ? " (degraded: " + std::to_string(c.patches_used) + " patches, " +
                              std::to_string(cameras_used) + " cameras)"
                        : ""));
  }

  void on_command(const msg::OperatorCommand& m) {
    const std::string target = m.target().to_string();
    if (!target.empty() && target != ctx_.name()) return;
    if (m.action() != msg::OP_TEACH) return;
    std::lock_guard lock(mutex_);
    if (config_.goal_source != "taught") {
      spdlog::error("TEACH refused: the goal comes from goal/<camera>/points (goal.source=topic)");
      return;
    }
    const bool fresh = last_points_rx_ns_ > 0 &&
                       runtime::monotonic_ns() - last_points_rx_ns_ < config_.points_timeout_ms * 1e6;
    if (!fresh || teach_window_.size() < static_cast<std::size_t>(config_.teach_frames)) {
      spdlog::error("TEACH refused: {} of {} paired samples with every patch in every camera",
                    teach_window_.size(), config_.teach_frames);
      ctx_.health().set(msg::HEALTH_WARNING, "TEACH refused: patches not all seen");
      return;
    }
    ImageGoal goal;
    double spread = 0;
    for (std::size_t i = 0; i < cameras_.size(); ++i) {
      PixelMap mean;
      for (const auto& set : teach_window_) {
        for (const auto& [id, px] : set[i]) {
          mean.try_emplace(id, Eigen::Vector2d::Zero()).first->second +=
              px / double(teach_window_.size());
        }
      }
      for (const auto& set : teach_window_) {
        for (const auto& [id, px] : set[i]) spread = std::max(spread, (px - mean[id]).norm());
      }
      goal.cameras[cameras_[i]->name] = mean;
    }
    if (spread > config_.teach_max_spread_px) {
      spdlog::error("TEACH refused: a patch moved {:.3f} px over the window (limit {})", spread,
                    config_.teach_max_spread_px);
      ctx_.health().set(msg::HEALTH_WARNING, "TEACH refused: the robot moves");
      return;
    }
    goal.calibration_hash = calibration_hash_;
    goal.taught_at_ns = runtime::now_ns();
    try {
      save_image_goal(config_.goal_file, goal);
    } catch (const std::exception& e) {
      spdlog::error("TEACH failed: {}", e.what());
      return;
    }
    for (auto& cam : cameras_) cam->goal = goal.cameras.at(cam->name);
    publish_goals(goal.taught_at_ns);
    ctx_.health().set_stat("has_goal", 1);
    ctx_.health().beat();
    spdlog::info("goal taught (mean of {} paired samples, spread {:.4f} px) and saved to {}",
                 teach_window_.size(), spread, config_.goal_file);
  }

  // Keeps the gateway fed: the last screw again while the points are fresh, zero once they are
  // older than points_timeout_ms; samples that waited too long for their partner are servoed on.
  void on_idle_tick() {
    std::lock_guard lock(mutex_);
    const std::int64_t now = runtime::monotonic_ns();
    for (auto& ready : pairer_.expire(now)) servo(ready);
    const std::int64_t age_ns = now - last_points_rx_ns_;
    if (last_points_rx_ns_ == 0 || age_ns > config_.points_timeout_ms * 1e6) {
      teach_window_.clear();
      publish_zero("no image points for " + std::to_string(age_ns / 1000000) + " ms");
      return;
    }
    publish(last_screw_);
  }

  void publish_zero(const std::string& why) {
    last_screw_.setZero();
    publish(last_screw_);
    ctx_.health().set_stat("converged", 0);
    ctx_.health().set(msg::HEALTH_WARNING, "zero screw: " + why);
  }

  void publish(const geometry::Vector6d& screw) {
    msg::VelocityScrew s;
    s.header().stamp_ns(runtime::now_ns());
    s.header().frame_id("base");
    s.header().seq(++seq_);
    s.source_image_stamp_ns(source_stamp_ns_);
    s.joint_state_stamp_ns(joint_echo_.stamp_ns());
    msg_convert::set_twist(s, screw);
    screw_pub_.publish(s);
  }

  runtime::Context& ctx_;
  const IbvsServoConfig& config_;
  stereo::PatchLayout layout_;
  IbvsGains gains_;
  std::string calibration_hash_;
  std::vector<std::unique_ptr<Camera>> cameras_;
  runtime::Publisher<msg::VelocityScrew> screw_pub_;
  runtime::JointStateEcho joint_echo_;
  std::mutex mutex_;
  stereo::StampPairer<PointsSample> pairer_;
  std::vector<std::vector<PixelMap>> teach_window_;
  std::optional<Eigen::Isometry3d> last_flange_;
  geometry::Vector6d last_screw_ = geometry::Vector6d::Zero();
  std::int64_t last_points_rx_ns_ = 0, source_stamp_ns_ = 0;
  std::uint64_t seq_ = 0, goal_seq_ = 0;
  std::unique_ptr<runtime::Subscriber<msg::OperatorCommand>> command_sub_;
};

}  // namespace
}  // namespace vigor::ibvs_servo

int main(int argc, char** argv) {
  return vigor::runtime::component_main<vigor::ibvs_servo::IbvsServo,
                                        vigor::ibvs_servo::IbvsServoConfig>(
      argc, argv, "ibvs_servo",
      "Fixed-stereo image-based servo (paper §3.2): markers/<camera>/points in, the base-frame "
      "screw [V_R Omega_R] out on robot/cmd_screw; TEACH registers the current image position "
      "as the goal.");
}
