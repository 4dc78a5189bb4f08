// goal_transfer: the fixed-stereo servo's goal through the projective 4x4 homography of paper
// §3.3-3.4 (Fig. 6). camera/<name>/frame in (the workpiece's coded targets are detected here),
// markers/<name>/points in (the effector's patches, from marker_tracker), goal/<name>/points out
// (s*, each point with its predicted sigma) for ibvs_servo (goal.source=topic).
//
// The goal's life:
//   TEACH (vigor op teach --target goal_transfer): the reference pair, averaged over `frames`
//     paired exposures, stored atomically with the hashes of the files that gave the ids their
//     meaning; any goal is withdrawn (it belonged to the old reference).
//   COMPUTE_GOAL (vigor op goal): the current pair, averaged, against the reference: H, the
//     effector's reference points transferred and back-projected, checked for sigma and for
//     reachability; published and then frozen (never recomputed on its own, refused while armed).
//   The workpiece seen elsewhere (its targets' median displacement above workpiece.moved_px):
//     the goal is withdrawn (an empty goal: the servo's screw is zero) and goal_ready falls, which
//     the gateway's interlock (arm.interlocks=goal_transfer.goal_ready) turns into a stop.
#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <optional>

#include "vigor/goal_transfer/goal_computation.hpp"
#include "vigor/goal_transfer/observation_window.hpp"
#include "vigor/goal_transfer/reachability.hpp"
#include "vigor/goal_transfer/reference_file.hpp"
#include "vigor/goal_transfer/workpiece_monitor.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/msg_convert/convert.hpp"
#include "vigor/projective/refusal.hpp"
#include "vigor/runtime/atomic_file.hpp"
#include "vigor/runtime/component.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/stereo/ideal_pixels.hpp"
#include "vigor/stereo/rig_calibration.hpp"
#include "vigor/stereo/stamp_pairer.hpp"
#include "vigor/stereo/target_detector.hpp"

namespace vigor::goal_transfer {
namespace {

struct GoalTransferConfig {
  std::string calibration_file, patches_file, targets_file, camera_names, reference_file,
      command_topic;
  int frames = 10, workpiece_frames = 3;
  double max_spread_px = 0, monitor_rate_hz = 0, collect_rate_hz = 0, moved_px = 0,
         pair_tolerance_ms = 0, pair_wait_ms = 0, joint_margin_deg = 0;
  std::vector<double> use_targets;
  GoalOptions goal;
  stereo::TargetDetectorOptions detector;

  void declare(runtime::Parameters& p) {
    p.declare("calibration_file", calibration_file, "",
              "rig calibration: the lenses' distortion (always) and the cameras' poses (only to "
              "check the goal's reachability)");
    p.declare("patches_file", patches_file, "", "the effector's control patches (layout file)");
    p.declare("targets_file", targets_file, "",
              "the workpiece's coded targets (its hash is kept with the reference)");
    p.declare("cameras", camera_names, "left,right", "the two cameras, comma-separated");
    p.declare("reference_file", reference_file, "goal_reference.yaml",
              "where the reference pair is kept (TEACH writes it)");
    p.declare("command_topic", command_topic, "operator/command", "OperatorCommand input");
    p.declare("frames", frames, 10,
              "a reference or a goal is the mean of this many paired exposures", {1, 1000});
    p.declare("max_spread_px", max_spread_px, 0.3,
              "refused while a point moves more than this over those exposures", {0.01, 100.0});
    p.declare("monitor_rate_hz", monitor_rate_hz, 5.0,
              "exposures per second searched for targets while watching the workpiece",
              {0.1, 1000.0});
    p.declare("collect_rate_hz", collect_rate_hz, 10.0,
              "exposures per second averaged for a reference or a goal (at most the cameras' "
              "rate; lower leaves the cameras' host more time)",
              {0.1, 1000.0});
    p.declare("workpiece.moved_px", moved_px, 1.0,
              "the goal is withdrawn when the targets' median displacement exceeds this",
              {0.05, 1000.0});
    p.declare("workpiece.frames", workpiece_frames, 3, "... on this many consecutive exposures",
              {1, 1000});
    p.declare("pair.tolerance_ms", pair_tolerance_ms, 1.0,
              "two cameras' samples within this are one exposure", {0.0, 1000.0});
    p.declare("pair.wait_ms", pair_wait_ms, 200.0,
              "an exposure still incomplete after this is dropped", {1.0, 10000.0});
    p.declare("fundamental.ransac_threshold_px", goal.two_view.ransac_threshold_px, 0.5,
              "a match's largest distance to its epipolar lines", {0.01, 100.0});
    p.declare("min_parallax_px", goal.two_view.min_parallax_px, 1.0,
              "refused when the points fit one plane (or one line) within this rms", {0.0, 1000.0});
    p.declare("homography.inlier_threshold_px", goal.homography.inlier_threshold_px, 1.0,
              "a target fits H when it reprojects within this in each of the four images",
              {0.01, 100.0});
    p.declare("goal.max_sigma_px", goal.max_sigma_px, 0.5,
              "a goal point predicted less precise than this is refused", {0.001, 100.0});
    p.declare("reach.joint_margin_deg", joint_margin_deg, 3.0,
              "the goal's joints at least this far inside every limit", {0.0, 90.0});
    p.declare("targets.use", use_targets, {},
              "the target ids H is computed from (empty: every one seen in the four images)");
    p.declare("targets.min_contrast", detector.min_contrast, 20.0,
              "a target's white - dark at least this, grey levels", {1.0, 255.0});
    p.declare("targets.max_radius_px", detector.max_radius_px, 16.0,
              "a target's centre disk at most this big, px", {2.0, 500.0});
  }
};

class GoalTransfer {
 public:
  GoalTransfer(runtime::Context& ctx, const GoalTransferConfig& config)
      : ctx_(ctx),
        config_(config),
        names_(camera_pair(config.camera_names)),
        layout_(load_layout(config.patches_file)),
        arm_(kinematics::rx90_model()),
        window_(static_cast<std::size_t>(config.frames), config.max_spread_px),
        monitor_({config.moved_px, 3, config.workpiece_frames}),
        pairer_(4, static_cast<std::int64_t>(config.pair_tolerance_ms * 1e6),
                static_cast<std::int64_t>(config.pair_wait_ms * 1e6)) {
    if (config.calibration_file.empty()) throw runtime::ConfigError("calibration_file: required");
    if (config.targets_file.empty()) throw runtime::ConfigError("targets_file: required");
    targets_hash_ = runtime::file_hash(config.targets_file);
    patches_hash_ = runtime::file_hash(config.patches_file);
    const stereo::RigCalibration rig = stereo::load_rig_calibration(config.calibration_file);
    for (std::size_t c = 0; c < 2; ++c) {
      const stereo::CameraCalibration* k = rig.find(names_[c]);
      if (!k)
        throw runtime::ConfigError("cameras: '" + names_[c] + "' is not in " +
                                   config.calibration_file);
      models_.emplace_back(k->intrinsics);
      camera_from_base_[c] = k->camera_from_base();
    }
    for (double id : config.use_targets) {
      if (id < 0 || id != std::floor(id)) {
        throw runtime::ConfigError("targets.use: " + std::to_string(id) + " is not a target id");
      }
      goal_options_.use_targets.insert(static_cast<std::uint32_t>(id));
    }
    goal_options_.two_view = config.goal.two_view;
    goal_options_.homography = config.goal.homography;
    goal_options_.homography.min_parallax_px = config.goal.two_view.min_parallax_px;
    goal_options_.max_sigma_px = config.goal.max_sigma_px;
    monitor_period_ns_ = static_cast<std::int64_t>(1e9 / config.monitor_rate_hz);
    collect_period_ns_ = static_cast<std::int64_t>(1e9 / config.collect_rate_hz);
    auto& h = ctx.health();
    h.set_stat("has_reference", 0);
    h.set_stat("goal_ready", 0);
    // Counters an operator program waits on (a request answered either way).
    h.set_stat("references_taken", 0);
    h.set_stat("goals_computed", 0);
    h.set_stat("goals_refused", 0);
    load_reference();
    for (std::size_t c = 0; c < 2; ++c) {
      cameras_[c].goal_pub = std::make_unique<runtime::Publisher<msg::ImagePoints>>(
          ctx.participant(), "goal/" + names_[c] + "/points", runtime::QosKind::kLatched);
    }
    // An empty goal first: a servo that comes up before any goal holds still.
    publish_goal(nullptr);
    joints_sub_ = std::make_unique<runtime::Subscriber<msg::JointState>>(
        ctx.participant(), "robot/joint_state", runtime::QosKind::kState,
        [this](const msg::JointState& m, const runtime::SampleMeta&) { on_joints(m); });
    status_sub_ = std::make_unique<runtime::Subscriber<msg::RobotStatus>>(
        ctx.participant(), "robot/status", runtime::QosKind::kLatched,
        [this](const msg::RobotStatus& m, const runtime::SampleMeta&) {
          armed_ = m.mode() == msg::ROBOT_ARMED;
        });
    command_sub_ = std::make_unique<runtime::Subscriber<msg::OperatorCommand>>(
        ctx.participant(), config.command_topic, runtime::QosKind::kEvent,
        [this](const msg::OperatorCommand& m, const runtime::SampleMeta&) { on_command(m); });
    for (std::size_t c = 0; c < 2; ++c) {
      cameras_[c].markers_sub = std::make_unique<runtime::Subscriber<msg::ImagePoints>>(
          ctx.participant(), "markers/" + names_[c] + "/points", runtime::QosKind::kState,
          [this, c](const msg::ImagePoints& m, const runtime::SampleMeta&) { on_markers(c, m); });
      cameras_[c].frame_sub = std::make_unique<runtime::Subscriber<msg::ImageFrame>>(
          ctx.participant(), "camera/" + names_[c] + "/frame", runtime::QosKind::kImageFrame,
          [this, c](const msg::ImageFrame& m, const runtime::SampleMeta& meta) {
            on_frame(c, m, meta);
          });
    }
    spdlog::info("goal_transfer: cameras {} and {}, targets {}, reference {}", names_[0], names_[1],
                 config.targets_file, config.reference_file);
  }

  // The subscriptions go first: none of their callbacks may run into members being destroyed.
  ~GoalTransfer() {
    command_sub_.reset();
    status_sub_.reset();
    joints_sub_.reset();
    for (auto& cam : cameras_) {
      cam.frame_sub.reset();
      cam.markers_sub.reset();
    }
  }
  GoalTransfer(const GoalTransfer&) = delete;
  GoalTransfer& operator=(const GoalTransfer&) = delete;

 private:
  enum class Request { kNone, kReference, kGoal };

  struct Camera {
    std::mutex mutex;  // the frame copy and the detector's scratch
    cv::Mat frame, gray;
    std::int64_t frame_bucket = -1, marker_bucket = -1;
    std::unique_ptr<runtime::Subscriber<msg::ImageFrame>> frame_sub;
    std::unique_ptr<runtime::Subscriber<msg::ImagePoints>> markers_sub;
    std::unique_ptr<runtime::Publisher<msg::ImagePoints>> goal_pub;
  };

  static std::array<std::string, 2> camera_pair(const std::string& text) {
    const auto names = stereo::camera_names(text);
    if (names.size() != 2)
      throw runtime::ConfigError("cameras: exactly two cameras, got '" + text + "'");
    return {names[0], names[1]};
  }
  static stereo::PatchLayout load_layout(const std::string& path) {
    if (path.empty()) throw runtime::ConfigError("patches_file: required");
    return stereo::load_patch_layout(path);
  }

  void load_reference() {
    try {
      Reference r = goal_transfer::load_reference(config_.reference_file, names_);
      if (r.targets_file_hash != targets_hash_ || r.patches_file_hash != patches_hash_) {
        spdlog::error(
            "refusing the reference in {}: taken with another targets file or patch "
            "layout; teach again",
            config_.reference_file);
        ctx_.health().set(msg::HEALTH_WARNING, "reference refused: taken with other model files");
        return;
      }
      reference_ = std::move(r);
      ctx_.health().set_stat("has_reference", 1);
      ctx_.health().set(msg::HEALTH_WARNING, "no goal yet (vigor op goal)");
      spdlog::info("reference loaded from {}", config_.reference_file);
    } catch (const std::exception& e) {
      spdlog::warn("no reference yet ({}); send TEACH", e.what());
      ctx_.health().set(msg::HEALTH_WARNING,
                        "no reference yet (vigor op teach --target goal_transfer)");
    }
  }

  // The six arm joints come first (JointState.idl), a turntable's angle after them.
  void on_joints(const msg::JointState& m) {
    if (m.position().size() < 6) return;
    kinematics::JointVector q;
    for (int i = 0; i < 6; ++i) q(i) = m.position()[static_cast<std::size_t>(i)];
    if (!q.allFinite()) return;
    std::lock_guard lock(mutex_);
    joints_ = q;
  }

  void on_command(const msg::OperatorCommand& m) {
    const std::string target = m.target().to_string();
    if (!target.empty() && target != ctx_.name()) return;
    if (m.action() != msg::OP_TEACH && m.action() != msg::OP_COMPUTE_GOAL) return;
    const bool teach = m.action() == msg::OP_TEACH;
    if (armed_) {
      // Frozen while servoing: the goal the servo is following does not change under it.
      spdlog::warn("{} refused: the robot is armed (the goal is frozen while servoing)",
                   teach ? "TEACH" : "COMPUTE_GOAL");
      return;
    }
    std::lock_guard lock(mutex_);
    if (!teach && !reference_) {
      spdlog::warn("COMPUTE_GOAL refused: no reference (vigor op teach --target goal_transfer)");
      ctx_.health().set(msg::HEALTH_WARNING, "goal refused: no reference yet");
      return;
    }
    request_ = teach ? Request::kReference : Request::kGoal;
    window_.clear();
    spdlog::info("{}: averaging {} exposures", teach ? "TEACH" : "COMPUTE_GOAL", config_.frames);
  }

  // Both cameras expose together and the markers carry their frame's stamp, so every stream
  // taking the first exposure of each period takes the same exposures: 4 parts of one exposure
  // reach the pairer, and no other exposure's part supersedes one of them.
  bool first_in_period(std::int64_t& last_bucket, std::int64_t stamp_ns, bool collecting) const {
    const std::int64_t bucket = stamp_ns / (collecting ? collect_period_ns_ : monitor_period_ns_);
    if (bucket == last_bucket) return false;
    last_bucket = bucket;
    return true;
  }

  // What the streams are wanted for, read once under one lock: a frame or a marker set is judged
  // by one state, not by a request that changed between two reads.
  struct Wanted {
    bool collecting = false;        // a TEACH or COMPUTE_GOAL is gathering exposures
    bool reference_active = false;  // the workpiece monitor watches against the reference
    bool any() const { return collecting || reference_active; }
  };
  Wanted wanted() {
    std::lock_guard lock(mutex_);
    return {request_ != Request::kNone, reference_.has_value()};
  }

  void on_frame(std::size_t c, const msg::ImageFrame& m, const runtime::SampleMeta& meta) {
    Camera& cam = cameras_[c];
    std::lock_guard cam_lock(cam.mutex);
    const Wanted w = wanted();
    if (!w.any()) return;  // nothing to watch, nothing asked
    if (!first_in_period(cam.frame_bucket, m.stamp_ns(), w.collecting)) return;
    const std::int64_t t0 = runtime::monotonic_ns();
    PixelsById found;
    try {
      msg_convert::view_of(m).copyTo(cam.frame);
      if (!meta.still_valid()) throw std::invalid_argument("frame overwritten while copying it");
      const cv::Mat image = msg_convert::mono8_of(cam.frame, cam.gray);
      for (const auto& t : stereo::detect_coded_targets(image, config_.detector)) {
        found[static_cast<std::uint32_t>(t.id)] = t.centre;
      }
    } catch (const std::invalid_argument& e) {
      spdlog::warn("camera/{}/frame: {}", names_[c], e.what());
      return;
    }
    ctx_.health().set_stat(names_[c] + ".targets", static_cast<double>(found.size()));
    ctx_.health().set_stat(names_[c] + ".detect_ms", (runtime::monotonic_ns() - t0) * 1e-6);
    push(c, m.stamp_ns(), std::move(found));
  }

  void on_markers(std::size_t c, const msg::ImagePoints& m) {
    PixelsById patches;
    for (const auto& p : m.points()) {
      if (!p.valid()) continue;
      if (!std::isfinite(p.u()) || !std::isfinite(p.v()) || p.id() < 1 || p.id() > 64) return;
      patches[p.id()] = Eigen::Vector2d(p.u(), p.v());
    }
    Camera& cam = cameras_[c];
    const Wanted w = wanted();
    if (!w.any()) return;  // as on_frame: nothing to pair with
    {
      std::lock_guard cam_lock(cam.mutex);
      if (!first_in_period(cam.marker_bucket, m.header().stamp_ns(), w.collecting)) return;
    }
    push(2 + c, m.header().stamp_ns(), std::move(patches));
  }

  // Streams 0, 1: the targets in each camera; 2, 3: the patches.
  void push(std::size_t stream, std::int64_t stamp_ns, PixelsById points) {
    std::lock_guard lock(mutex_);
    for (auto& ready : pairer_.push(stream, stamp_ns, std::move(points), runtime::monotonic_ns())) {
      ctx_.health().set_stat("exposures_complete", static_cast<double>(pairer_.paired()));
      ctx_.health().set_stat("exposures_incomplete", static_cast<double>(pairer_.unpaired()));
      if (!ready.paired) continue;  // an exposure one part of which never came
      StereoObservation o;
      for (std::size_t k = 0; k < 2; ++k) {
        o.targets[k] = *ready.samples[k];
        o.effector[k] = *ready.samples[2 + k];
      }
      on_observation(o);
    }
  }

  void on_observation(const StereoObservation& o) {
    if (request_ != Request::kNone) {
      window_.push(o);
      if (window_.full()) finish_request();
      return;
    }
    if (!goal_) return;
    const WorkpieceVerdict v = monitor_.update(o.targets);
    ctx_.health().set_stat("workpiece_shift_px", v.median_px);
    if (v.moved) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "the workpiece moved (targets %.2f px from where they were): goal withdrawn "
                    "(vigor op goal)",
                    v.median_px);
      spdlog::warn("{}", buf);
      withdraw(buf);
    }
  }

  void finish_request() {
    const Request r = request_;
    request_ = Request::kNone;
    std::string why;
    const auto mean = window_.mean(&why);
    window_.clear();
    if (!mean) {
      refuse(r, why);
      return;
    }
    if (r == Request::kReference) {
      take_reference(*mean);
    } else {
      compute(*mean);
    }
  }

  void refuse(Request r, const std::string& why) {
    const char* what = r == Request::kReference ? "TEACH" : "COMPUTE_GOAL";
    if (r == Request::kGoal)
      ctx_.health().set_stat("goals_refused", static_cast<double>(++goals_refused_));
    spdlog::error("{} refused: {}", what, why);
    ctx_.health().set(msg::HEALTH_WARNING, std::string(what) + " refused: " + why);
  }

  void take_reference(const StereoObservation& mean) {
    for (std::size_t c = 0; c < 2; ++c) {
      if (mean.effector[c].size() < 3) {
        refuse(Request::kReference,
               "fewer than 3 control patches seen steadily in camera " + names_[c]);
        return;
      }
      if (mean.targets[c].size() < 5) {
        refuse(Request::kReference, "fewer than 5 targets seen steadily in camera " + names_[c]);
        return;
      }
    }
    Reference r;
    r.observation = mean;
    r.targets_file_hash = targets_hash_;
    r.patches_file_hash = patches_hash_;
    r.taken_at_ns = runtime::now_ns();
    try {
      save_reference(config_.reference_file, names_, r);
    } catch (const std::exception& e) {
      refuse(Request::kReference, e.what());
      return;
    }
    reference_ = std::move(r);
    withdraw("a new reference: no goal yet (vigor op goal)");
    ctx_.health().set_stat("has_reference", 1);
    ctx_.health().set_stat("references_taken", static_cast<double>(++references_taken_));
    spdlog::info(
        "reference taken: {} / {} targets, {} / {} patches, kept in {} ({} complete "
        "exposures so far, {} incomplete)",
        mean.targets[0].size(), mean.targets[1].size(), mean.effector[0].size(),
        mean.effector[1].size(), config_.reference_file, pairer_.paired(), pairer_.unpaired());
  }

  StereoObservation ideal(const StereoObservation& o) const {
    StereoObservation out;
    for (std::size_t c = 0; c < 2; ++c) {
      for (const auto& [id, px] : o.targets[c])
        out.targets[c][id] = stereo::ideal_pixel(models_[c], px);
      for (const auto& [id, px] : o.effector[c])
        out.effector[c][id] = stereo::ideal_pixel(models_[c], px);
    }
    return out;
  }

  void compute(const StereoObservation& mean) {
    Goal goal;
    try {
      goal = compute_goal(ideal(reference_->observation), ideal(mean), goal_options_);
    } catch (const projective::Refusal& e) {
      refuse(Request::kGoal, e.what());
      withdraw(std::string("goal refused: ") + e.what());
      return;
    }
    // Back to detected pixels, what the servo compares with the tracker's.
    PublishedGoal published;
    for (std::size_t c = 0; c < 2; ++c) {
      for (const auto& [id, g] : goal.points[c]) {
        Eigen::Vector2d px;
        if (!stereo::detected_pixel(models_[c], g.pixel, px)) continue;
        published.pixels[c][id] = px;
        published.sigma[c][id] = g.sigma_px;
      }
    }
    if (!joints_) {
      refuse(Request::kGoal, "no joint state yet: reachability cannot be checked");
      withdraw("goal refused: no joint state");
      return;
    }
    ReachabilityOptions reach;
    reach.joint_margin_rad = config_.joint_margin_deg * M_PI / 180;
    const Reachability r =
        check_reachability(published.pixels,
                           {stereo::CameraView{&models_[0], camera_from_base_[0]},
                            stereo::CameraView{&models_[1], camera_from_base_[1]}},
                           layout_, arm_, *joints_, reach);
    if (!r.reachable) {
      refuse(Request::kGoal, "unreachable: " + r.reason);
      withdraw("goal refused: unreachable: " + r.reason);
      return;
    }
    goal_ = published;
    monitor_.reset(mean.targets);
    publish_goal(&published);
    auto& h = ctx_.health();
    h.set_stat("goal_ready", 1);
    h.set_stat("goals_computed", static_cast<double>(++goals_computed_));
    h.set_stat("goal_sigma_px", goal.worst_sigma_px);
    h.set_stat("targets_used", static_cast<double>(goal.targets_used.size()));
    h.set_stat("targets_offered", static_cast<double>(goal.targets_offered));
    h.set_stat("homography_rms_px", goal.homography_rms_px);
    h.set_stat("detector_sigma_px", goal.detector_sigma_px);
    h.set_stat("workpiece_shift_px", 0);
    h.set(msg::HEALTH_OK, "goal ready");
    spdlog::info(
        "goal computed from {} of {} targets: H rms {:.3f} px, detector sigma {:.3f} px, "
        "worst goal sigma {:.3f} px; reachable",
        goal.targets_used.size(), goal.targets_offered, goal.homography_rms_px,
        goal.detector_sigma_px, goal.worst_sigma_px);
  }

  struct PublishedGoal {
    std::array<PixelsById, 2> pixels;
    std::array<std::map<std::uint32_t, double>, 2> sigma;
  };

  void withdraw(const std::string& why) {
    const bool had = goal_.has_value();
    goal_.reset();
    ctx_.health().set_stat("goal_ready", 0);
    ctx_.health().set(msg::HEALTH_WARNING, why);
    if (had) publish_goal(nullptr);
  }

  // nullptr: the empty goal (the servo holds still).
  void publish_goal(const PublishedGoal* goal) {
    const std::int64_t now = runtime::now_ns();
    for (std::size_t c = 0; c < 2; ++c) {
      msg::ImagePoints m;
      m.header().stamp_ns(now);
      m.header().frame_id(names_[c]);
      m.header().seq(++goal_seq_);
      m.camera_id(names_[c]);
      if (goal) {
        for (const auto& [id, px] : goal->pixels[c]) {
          msg::ImagePoint p;
          p.id(id);
          p.u(px.x());
          p.v(px.y());
          p.valid(true);
          p.sigma(goal->sigma[c].at(id));
          m.points().push_back(p);
        }
      }
      cameras_[c].goal_pub->publish(m);
    }
  }

  runtime::Context& ctx_;
  GoalTransferConfig config_;
  std::array<std::string, 2> names_;
  stereo::PatchLayout layout_;
  kinematics::ArmModel arm_;
  std::vector<geometry::CameraModel> models_;
  std::array<Eigen::Isometry3d, 2> camera_from_base_;
  std::string targets_hash_, patches_hash_;
  GoalOptions goal_options_;
  std::int64_t monitor_period_ns_ = 0, collect_period_ns_ = 0;
  std::atomic<bool> armed_{false};

  std::mutex mutex_;  // everything below
  std::optional<Reference> reference_;
  std::optional<PublishedGoal> goal_;
  std::optional<kinematics::JointVector> joints_;
  Request request_ = Request::kNone;
  ObservationWindow window_;
  WorkpieceMonitor monitor_;
  stereo::StampPairer<PixelsById> pairer_;
  std::uint64_t goal_seq_ = 0, references_taken_ = 0, goals_computed_ = 0, goals_refused_ = 0;

  std::array<Camera, 2> cameras_;
  std::unique_ptr<runtime::Subscriber<msg::JointState>> joints_sub_;
  std::unique_ptr<runtime::Subscriber<msg::RobotStatus>> status_sub_;
  std::unique_ptr<runtime::Subscriber<msg::OperatorCommand>> command_sub_;
};

}  // namespace
}  // namespace vigor::goal_transfer

int main(int argc, char** argv) {
  return vigor::runtime::component_main<vigor::goal_transfer::GoalTransfer,
                                        vigor::goal_transfer::GoalTransferConfig>(
      argc, argv, "goal_transfer",
      "The fixed-stereo servo's goal through the projective 4x4 homography (paper §3.3-3.4): "
      "TEACH takes the reference pair (workpiece targets and effector patches), COMPUTE_GOAL "
      "transfers the taught effector into the current pair, goal/<camera>/points out.");
}
