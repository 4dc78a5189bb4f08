#include "cell_loop.hpp"

#include <cmath>
#include <stdexcept>

#include "vigor/edge_tracker/bsp_visibility.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/scene/model.hpp"

namespace vigor::experiments {

namespace {

using kinematics::JointVector;

constexpr int64_t kStartNs = 1'000'000'000;  // simulated time starts at 1 s (0 means "never")

int64_t to_ns(double ms) { return static_cast<int64_t>(std::llround(ms * 1e6)); }

controller_link::JointArray to_array(const JointVector& v) {
  controller_link::JointArray a{};
  for (int i = 0; i < kinematics::kJointCount; ++i) a[static_cast<size_t>(i)] = v[i];
  return a;
}

JointVector to_joints(const controller_link::JointArray& a) {
  return Eigen::Map<const JointVector>(a.data());
}

edge_tracker::EdgeTracker make_tracker(const CellLoopConfig& c) {
  return edge_tracker::EdgeTracker(
      std::make_shared<edge_tracker::BspVisibility>(scene::load_model(c.tracker_model_file)),
      geometry::CameraModel(c.tracker_intrinsics), c.tracker);
}

// The camera renders the loop's one cell model.
sim_camera::EyeInHandView view_of(const CellLoopConfig& c) {
  sim_camera::CellViewConfig view = c.view;
  view.cell = c.cell;
  return sim_camera::EyeInHandView::from_config(view);
}

}  // namespace

CellLoop::CellLoop(const CellLoopConfig& config)
    : config_(config),
      arm_(kinematics::rx90_model()),
      cell_(config.cell.model()),
      arm_sim_(config.sim.simulator(), config.sim.initial_q()),
      turntable_(cell_.turntable),
      gateway_(config.gateway, clock_),
      view_(view_of(config)),
      tracker_(make_tracker(config)),
      cycle_ns_(to_ns(config.sim.cycle_ms)),
      frame_ns_(static_cast<int64_t>(std::llround(1e9 / config.camera_rate_hz))),
      frame_to_servo_ns_(to_ns(config.camera_latency_ms + config.pipeline_ms)),
      command_latency_ns_(to_ns(config.sim.command_latency_ms)),
      now_ns_(kStartNs),
      next_exposure_ns_(kStartNs + frame_ns_) {
  if (config.tracker_initial_pose) tracker_.initialise(*config.tracker_initial_pose);
  if (config.tracker_camera_from_flange) {
    joint_motion_.emplace(arm_, *config.tracker_camera_from_flange);
    tracker_.set_motion_source(
        [this](int64_t from, int64_t to) { return joint_motion_->camera_motion(from, to); });
  }
  clock_.set(std::chrono::nanoseconds(now_ns_));
  gateway_.on_connected(static_cast<uint32_t>(cycle_ns_));
}

double CellLoop::now_s() const { return static_cast<double>(now_ns_ - kStartNs) * 1e-9; }

Eigen::Isometry3d CellLoop::base_from_flange() const {
  return arm_.base_from_flange(arm_sim_.position());
}

Eigen::Isometry3d CellLoop::base_from_camera() const {
  return cell_.base_from_camera(arm_, arm_sim_.position());
}

std::string CellLoop::teach() {
  const pose_servo::TeachOutcome taught = teach_window_.teach();
  if (!taught.target) return taught.refusal;
  target_ = *taught.target;
  return "";
}

void CellLoop::expose(int64_t t_ns) {
  const cv::Mat image = view_.render(arm_sim_.position(), turntable_.angle());
  edge_tracker::TrackResult result;  // without an initial pose the component answers INITIALISING
  result.status = edge_tracker::TrackStatus::kInitialising;
  // The exposure time, as the component passes its image's stamp: the same motion prediction.
  if (tracker_.initialised()) result = tracker_.track(image, t_ns);
  pending_frames_.push_back({t_ns + frame_to_servo_ns_, std::move(result)});
}

// pose_servo's on_pose, then the screw into the gateway at the frame's arrival time.
void CellLoop::deliver(const PendingFrame& frame) {
  clock_.set(std::chrono::nanoseconds(frame.due_ns));
  ++frames_;
  tracking_ = frame.result.status == edge_tracker::TrackStatus::kTracking &&
              geometry::is_finite(frame.result.camera_from_object);
  robot_gateway::ScrewInput screw;
  screw.frame_id = "camera";
  screw.joint_state_stamp_ns = joint_stamp_ns_;
  converged_ = false;
  if (!tracking_) {
    if (frame.result.status == edge_tracker::TrackStatus::kLost) ++lost_frames_;
    last_good_.reset();
    teach_window_.clear();
  } else {
    last_good_ = frame.result.camera_from_object;
    teach_window_.add(*last_good_);
    if (target_) {
      const pose_servo::ServoCommand c =
          pose_servo::compute_command(*last_good_, *target_, config_.gains);
      screw.twist = c.twist;
      converged_ = c.converged;
    }
  }
  gateway_.submit_screw(screw);
}

// robot_sim's ControllerServer::cycle with a client that always answers in time.
void CellLoop::controller_cycle() {
  clock_.set(std::chrono::nanoseconds(now_ns_));
  robot_sim::CycleInput in;
  if (answer_) {
    in.command_on_time = true;
    const JointVector v = to_joints(answer_->velocity);
    in.rearm_request = (answer_->flags & controller_link::command_flag::kRearm) && v.isZero(0);
    pending_commands_.push_back({now_ns_ + command_latency_ns_, v, answer_->state_sequence});
    answer_.reset();
  }
  while (!pending_commands_.empty() && pending_commands_.front().due_ns <= now_ns_) {
    in.apply_velocity = pending_commands_.front().velocity;
    in.apply_echo = pending_commands_.front().echo;
    pending_commands_.pop_front();
  }
  const double dt = static_cast<double>(cycle_ns_) * 1e-9;
  const controller_link::ControllerStatus before = arm_sim_.status();
  arm_sim_.step(dt, in);
  turntable_.step(dt);
  if (before == controller_link::ControllerStatus::kFaulted && arm_sim_.status() != before) {
    pending_commands_.clear();
  }
  controller_link::State s;
  s.cycle_index = cycle_index_++;
  s.cycle_time_ns = static_cast<uint64_t>(now_ns_);
  s.status = arm_sim_.status();
  s.faults = arm_sim_.faults();
  s.command_echo = arm_sim_.applied_echo();
  s.position = to_array(arm_sim_.measured_position());
  s.velocity = to_array(arm_sim_.velocity());
  s.turntable_angle = turntable_.angle();
  // The joint state the gateway publishes, as the tracker hears it (a turning table moves the
  // part, which the arm's motion does not describe: edge_tracker drops the history then).
  if (joint_motion_) {
    if (turntable_.angle() != last_turntable_angle_) joint_motion_->clear();
    last_turntable_angle_ = turntable_.angle();
    joint_motion_->observe(now_ns_, to_joints(s.position), to_joints(s.velocity));
  }
  answer_ = gateway_.on_state(++state_sequence_, s);
  // robot_gateway publishes the state, and the servo echoes the newest one it heard.
  gateway_.joint_state_published(now_ns_);
  joint_stamp_ns_ = now_ns_;
}

void CellLoop::step() {
  const int64_t cycle_at = now_ns_ + cycle_ns_;
  // Camera and tracker events up to this cycle, in time order.
  for (;;) {
    const int64_t next_delivery =
        pending_frames_.empty() ? INT64_MAX : pending_frames_.front().due_ns;
    const int64_t next = std::min(next_exposure_ns_, next_delivery);
    if (next > cycle_at) break;
    if (next == next_delivery) {
      const PendingFrame frame = std::move(pending_frames_.front());
      pending_frames_.pop_front();
      deliver(frame);
    } else {
      expose(next_exposure_ns_);
      next_exposure_ns_ += frame_ns_;
    }
  }
  now_ns_ = cycle_at;
  controller_cycle();
}

bool CellLoop::run_until(const std::function<bool()>& done, double timeout_s) {
  const int64_t until = now_ns_ + static_cast<int64_t>(std::llround(timeout_s * 1e9));
  while (now_ns_ < until) {
    step();
    if (done()) return true;
  }
  return false;
}

void CellLoop::run_for(double seconds) {
  run_until([] { return false; }, seconds);
}

}  // namespace vigor::experiments
