// edge_tracker: camera images in, TrackedPose (E = camera <- object) out, every frame
// (paper §2.3). The tracking itself is vigor::edge_tracker::EdgeTracker; this file wires it to
// topics.
#include <spdlog/spdlog.h>

#include <mutex>
#include <optional>

#include "vigor/edge_tracker/bsp_visibility.hpp"
#include "vigor/edge_tracker/edge_tracker.hpp"
#include "vigor/edge_tracker/joint_motion.hpp"
#include "vigor/edge_tracker/tracker_parameters.hpp"
#include "vigor/geometry/se3.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/msg_convert/convert.hpp"
#include "vigor/runtime/component.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/remote_clock.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/scene/model.hpp"

namespace vigor::edge_tracker {
namespace {

struct EdgeTrackerComponentConfig {
  std::string model_file, camera_info_file, camera_id, image_source, pose_topic, command_topic,
      init_pose_topic;
  std::vector<double> initial_pose;
  std::string joint_state_topic;
  std::vector<double> camera_from_flange;
  EdgeTrackerConfig tracker;

  void declare(runtime::Parameters& p) {
    p.declare("model_file", model_file, "",
              "CAD model (Wavefront .obj, ViSP .cao or STL .stl; metres)");
    p.declare("camera_info_file", camera_info_file, "",
              "camera file of the camera (ROS camera_info YAML or OpenCV calibration file)");
    p.declare("camera_id", camera_id, "eye", "Camera whose topics are read (camera/<id>/...)");
    p.declare("image_source", image_source, "frame",
              "frame: camera/<id>/frame (zero copy, same host); image: camera/<id>/image (compact)",
              {"frame", "image"});
    p.declare("pose_topic", pose_topic, "tracker/pose", "TrackedPose output");
    p.declare("command_topic", command_topic, "operator/command",
              "OperatorCommand input (SET_POSE re-initialises the tracker)");
    p.declare("initial_pose", initial_pose, {},
              "Start pose tx ty tz rx ry rz (camera <- object, m, rotation vector); empty: wait "
              "for SET_POSE or init_pose_topic");
    p.declare("init_pose_topic", init_pose_topic, "",
              "TrackedPose input (e.g. a coarse tracker's; camera <- object in this camera's "
              "frame): a TRACKING_OK sample (re)initialises the tracker while it has no pose or "
              "is LOST; empty: none");
    p.declare("joint_state_topic", joint_state_topic, "",
              "JointState input of the robot carrying the camera (eye-in-hand, e.g. "
              "robot/joint_state): each image's search starts where the reported joints have "
              "carried the camera since the last image; empty: constant-velocity prediction only");
    p.declare("calibration.camera_from_flange", camera_from_flange, {},
              "with joint_state_topic: the hand-eye mount tx ty tz rx ry rz (m, rotation vector), "
              "as the pose servo's");
    declare_tracker_parameters(p, tracker);
  }
};

msg::TrackingStatus to_msg(TrackStatus s) {
  switch (s) {
    case TrackStatus::kTracking:
      return msg::TRACKING_OK;
    case TrackStatus::kLost:
      return msg::TRACKING_LOST;
    case TrackStatus::kInitialising:
      return msg::TRACKING_INITIALISING;
  }
  return msg::TRACKING_LOST;
}

Eigen::Isometry3d pose_from_six(const std::vector<double>& v) {
  return geometry::from_translation_rotvec({v[0], v[1], v[2]}, {v[3], v[4], v[5]});
}

class EdgeTrackerComponent {
 public:
  EdgeTrackerComponent(runtime::Context& ctx, const EdgeTrackerComponentConfig& config)
      : ctx_(ctx),
        config_(config),
        tracker_(std::make_shared<BspVisibility>(load_model(config)),
                 geometry::CameraModel(load_intrinsics(config)), config.tracker),
        pose_pub_(ctx.participant(), config.pose_topic, runtime::QosKind::kState) {
    if (!config.initial_pose.empty()) {
      if (config.initial_pose.size() != 6) {
        throw runtime::ConfigError("initial_pose: expected 6 numbers or none");
      }
      tracker_.initialise(pose_from_six(config.initial_pose));
      spdlog::info("initialised from the configured pose");
    } else {
      const std::string or_topic =
          config.init_pose_topic.empty() ? "" : " or " + config.init_pose_topic;
      ctx.health().set(msg::HEALTH_WARNING,
                       "waiting for an initial pose (SET_POSE" + or_topic + ")");
    }
    if (!config.init_pose_topic.empty()) {
      if (config.init_pose_topic == config.pose_topic) {
        throw runtime::ConfigError("init_pose_topic: must differ from pose_topic (" +
                                   config.pose_topic + ")");
      }
      init_pose_sub_ = std::make_unique<runtime::Subscriber<msg::TrackedPose>>(
          ctx.participant(), config.init_pose_topic, runtime::QosKind::kState,
          [this](const msg::TrackedPose& m, const runtime::SampleMeta&) { on_init_pose(m); });
    }
    const std::string base = "camera/" + config.camera_id + "/";
    if (config.image_source == "frame") {
      frame_sub_ = std::make_unique<runtime::Subscriber<msg::ImageFrame>>(
          ctx.participant(), base + "frame", runtime::QosKind::kImageFrame,
          [this](const msg::ImageFrame& m, const runtime::SampleMeta& meta) {
            on_image(
                m.stamp_ns(), m.seq(), [&] { return msg_convert::view_of(m); }, meta);
          });
    } else {
      image_sub_ = std::make_unique<runtime::Subscriber<msg::Image>>(
          ctx.participant(), base + "image", runtime::QosKind::kImage,
          [this](const msg::Image& m, const runtime::SampleMeta& meta) {
            on_image(
                m.header().stamp_ns(), m.header().seq(), [&] { return msg_convert::view_of(m); },
                meta);
          });
    }
    command_sub_ = std::make_unique<runtime::Subscriber<msg::OperatorCommand>>(
        ctx.participant(), config.command_topic, runtime::QosKind::kEvent,
        [this](const msg::OperatorCommand& m, const runtime::SampleMeta&) { on_command(m); });
    if (!config.joint_state_topic.empty()) subscribe_joints(config);
  }

 private:
  static scene::Model load_model(const EdgeTrackerComponentConfig& c) {
    if (c.model_file.empty()) throw runtime::ConfigError("model_file: required");
    return scene::load_model(c.model_file);  // errors name the file and line
  }
  static geometry::CameraIntrinsics load_intrinsics(const EdgeTrackerComponentConfig& c) {
    if (c.camera_info_file.empty()) throw runtime::ConfigError("camera_info_file: required");
    return geometry::load_camera_info_yaml(c.camera_info_file);
  }

  void subscribe_joints(const EdgeTrackerComponentConfig& c) {
    if (c.camera_from_flange.size() != 6) {
      throw runtime::ConfigError(
          "calibration.camera_from_flange: 6 numbers required with joint_state_topic");
    }
    const Eigen::Isometry3d mount = pose_from_six(c.camera_from_flange);
    if (!geometry::is_finite(mount)) {
      throw runtime::ConfigError("calibration.camera_from_flange: not a finite pose");
    }
    joint_motion_.emplace(kinematics::rx90_model(), mount);
    tracker_.set_motion_source([this](int64_t from, int64_t to) {
      std::lock_guard lock(joint_mutex_);
      return joint_motion_->camera_motion(from, to);
    });
    joints_sub_ = std::make_unique<runtime::Subscriber<msg::JointState>>(
        ctx_.participant(), c.joint_state_topic, runtime::QosKind::kState,
        [this](const msg::JointState& m, const runtime::SampleMeta& meta) { on_joints(m, meta); });
    spdlog::info("motion prediction from {} and the hand-eye mount", c.joint_state_topic);
  }

  // Arm joints 0-5 feed the prediction; a turntable (joint 6) that turns moves the part, which
  // the arm's motion does not describe: the history is dropped and the tracker falls back to its
  // constant-velocity prediction until the table stands still again.
  void on_joints(const msg::JointState& m, const runtime::SampleMeta& meta) {
    if (m.position().size() < kinematics::kJointCount ||
        m.velocity().size() < kinematics::kJointCount) {
      if (!joints_refused_++)
        spdlog::warn("{}: fewer than 6 joints: ignored", config_.joint_state_topic);
      return;
    }
    kinematics::JointVector q, qdot;
    for (int i = 0; i < kinematics::kJointCount; ++i) {
      q(i) = m.position()[i];
      qdot(i) = m.velocity()[i];
    }
    std::lock_guard lock(joint_mutex_);
    // The gateway may run on another host, whose clock is not this one's: the joints are
    // looked up at the image's stamp, on this host's clock.
    const int64_t arrived =
        meta.reception_timestamp_ns > 0 ? meta.reception_timestamp_ns : runtime::now_ns();
    gateway_clock_.observe(m.header().stamp_ns(), arrived);
    if (m.position().size() > kinematics::kJointCount) {
      const double table = m.position()[kinematics::kJointCount];
      if (turntable_ && std::abs(table - *turntable_) > 1e-6) joint_motion_->clear();
      turntable_ = table;
    }
    if (!joint_motion_->observe(gateway_clock_.to_local(m.header().stamp_ns()), q, qdot) &&
        !joints_refused_++) {
      spdlog::warn("{}: a non-finite or out-of-order joint state: ignored",
                   config_.joint_state_topic);
    }
  }

  void on_command(const msg::OperatorCommand& m) {
    const std::string target = m.target().to_string();
    if (!target.empty() && target != ctx_.name()) return;
    if (m.action() != msg::OP_SET_POSE) return;
    std::vector<double> v(m.values().begin(), m.values().end());
    bool finite = v.size() == 6;
    for (double x : v) finite = finite && std::isfinite(x);
    if (!finite) {
      spdlog::warn("SET_POSE refused: expected 6 finite numbers");
      return;
    }
    std::lock_guard lock(mutex_);
    tracker_.initialise(pose_from_six(v));
    spdlog::info("re-initialised by SET_POSE from {}", m.issuer().to_string());
  }

  // A pose from another source: taken only while this tracker has nothing better.
  void on_init_pose(const msg::TrackedPose& m) {
    if (m.status() != msg::TRACKING_OK) return;
    std::string why;
    const std::optional<Eigen::Isometry3d> pose = msg_convert::pose_of(m, &why);
    if (!pose) {
      spdlog::warn("{}: pose refused: {}", config_.init_pose_topic, why);
      return;
    }
    std::lock_guard lock(mutex_);
    if (tracker_.initialised() && tracker_.status() != TrackStatus::kLost) return;
    tracker_.initialise(*pose);
    spdlog::info("{} from {}", last_status_ == TrackStatus::kLost ? "recovering" : "initialised",
                 config_.init_pose_topic);
  }

  template <class ViewFn>
  void on_image(int64_t stamp_ns, uint64_t seq, ViewFn view, const runtime::SampleMeta& meta) {
    std::lock_guard lock(mutex_);
    msg::TrackedPose out;
    out.header().stamp_ns(stamp_ns);
    out.header().frame_id("camera");
    out.header().seq(++pose_seq_);
    out.child_frame_id("object");
    out.image_seq(seq);
    if (!tracker_.initialised()) {
      out.status(msg::TRACKING_INITIALISING);
      out.reason("no initial pose");
      msg_convert::set_pose(out, Eigen::Isometry3d::Identity());
      pose_pub_.publish(out);
      return;
    }
    TrackResult r;
    const int64_t t0 = runtime::monotonic_ns();
    try {
      cv::Mat image = view();
      image = msg_convert::mono8_of(image, gray_);
      r = tracker_.track(image, stamp_ns);  // the pose predicted at the image's time
    } catch (const std::invalid_argument& e) {
      r.status = TrackStatus::kLost;
      r.reason = std::string("bad image: ") + e.what();
      r.camera_from_object = tracker_.pose();
    }
    if (!meta.still_valid()) {
      // The camera reused the frame's slot while we read it: the result may be from a torn image.
      r.status = TrackStatus::kLost;
      r.reason = "frame overwritten while tracking (tracker too slow for the camera)";
      tracker_.reinitialise_from_last_good();
    }
    if (!geometry::is_finite(r.camera_from_object)) {
      r.status = TrackStatus::kLost;
      r.reason = "non-finite pose";
      r.camera_from_object = Eigen::Isometry3d::Identity();
    }
    const double ms = (runtime::monotonic_ns() - t0) * 1e-6;
    msg_convert::set_pose(out, r.camera_from_object);
    for (int i = 0; i < 36; ++i) out.covariance()[i] = r.covariance(i / 6, i % 6);
    out.nodes_sampled(r.nodes_sampled);
    out.nodes_matched(r.nodes_matched);
    out.residual_px(r.residual_px);
    out.quality(r.quality);
    out.status(to_msg(r.status));
    out.reason(r.reason.substr(0, 127));
    pose_pub_.publish(out);

    auto& h = ctx_.health();
    h.set_stat("tracking", r.status == TrackStatus::kTracking ? 1 : 0);
    h.set_stat("nodes", r.nodes_sampled);
    h.set_stat("matched", r.nodes_matched);
    h.set_stat("residual_px", r.residual_px);
    h.set_stat("ms_per_frame", ms);
    h.set_stat("spacing_px", r.spacing_px);
    // 0: none, 1: constant velocity, 2: the robot's joints
    h.set_stat("prediction", static_cast<double>(r.prediction));
    if (r.status == TrackStatus::kLost) ++lost_frames_;
    h.set_stat("lost_frames", static_cast<double>(lost_frames_));
    if (r.status == TrackStatus::kLost) {
      if (last_status_ != TrackStatus::kLost) spdlog::warn("LOST: {}", r.reason);
      h.set(msg::HEALTH_WARNING, "lost: " + r.reason);
    } else {
      if (last_status_ == TrackStatus::kLost && r.status == TrackStatus::kTracking) {
        spdlog::info("tracking again");
      }
      // While INITIALISING, why it is not TRACKING yet (the verification's reason).
      h.set(msg::HEALTH_OK, r.reason.empty() ? std::string(to_string(r.status))
                                             : std::string(to_string(r.status)) + ": " + r.reason);
    }
    last_status_ = r.status;
  }

  runtime::Context& ctx_;
  const EdgeTrackerComponentConfig& config_;
  std::mutex mutex_;
  EdgeTracker tracker_;
  cv::Mat gray_;
  uint64_t pose_seq_ = 0;
  uint64_t lost_frames_ = 0;
  std::mutex joint_mutex_;  // the joints arrive on another thread than the images
  std::optional<JointMotion> joint_motion_;
  runtime::RemoteClock gateway_clock_;
  std::optional<double> turntable_;
  uint64_t joints_refused_ = 0;
  std::unique_ptr<runtime::Subscriber<msg::JointState>> joints_sub_;
  TrackStatus last_status_ = TrackStatus::kInitialising;
  runtime::Publisher<msg::TrackedPose> pose_pub_;
  std::unique_ptr<runtime::Subscriber<msg::ImageFrame>> frame_sub_;
  std::unique_ptr<runtime::Subscriber<msg::Image>> image_sub_;
  std::unique_ptr<runtime::Subscriber<msg::OperatorCommand>> command_sub_;
  std::unique_ptr<runtime::Subscriber<msg::TrackedPose>> init_pose_sub_;
};

}  // namespace
}  // namespace vigor::edge_tracker

int main(int argc, char** argv) {
  return vigor::runtime::component_main<vigor::edge_tracker::EdgeTrackerComponent,
                                        vigor::edge_tracker::EdgeTrackerComponentConfig>(
      argc, argv, "edge_tracker",
      "Model-based edge tracker (paper §2.3): camera images in, TrackedPose out, every frame.");
}
