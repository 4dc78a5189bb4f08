#pragma once
// The eye-in-hand cell of deploy/cell-eye-in-hand.yaml in one process and in simulated time,
// through the libraries its processes use (issue 4: "an experiment may run the pipeline in one
// process through the same libraries"):
//
//   robot_sim     ArmSimulator + Turntable, one step per control cycle (4 ms), encoder noise,
//                 command latency; each cycle's State goes to the gateway, whose Command is
//                 applied on the next cycle (as over TCP: the answer to State k arrives for k+1)
//   robot_gateway GatewayCore on a simulated clock (the time of the event it handles)
//   sim_camera    EyeInHandView renders at each exposure (25 Hz) from the arm's TRUE joints
//                 (the process uses the gateway's measured ones: with encoder noise injected the
//                 image would move with the noise, which a real camera does not see); the frame
//                 reaches the tracker latency_ms after its exposure
//   edge_tracker  EdgeTracker, started from the cell file's initial_pose
//   pose_servo    compute_command on every TRACKING pose against the taught target; a zero screw
//                 otherwise; the screw reaches the gateway pipeline_ms after the frame
//
// Not thread-safe; everything happens in step().

#include <Eigen/Geometry>
#include <deque>
#include <functional>
#include <optional>
#include <string>

#include "cell_config.hpp"
#include "vigor/edge_tracker/joint_motion.hpp"
#include "vigor/robot_gateway/clock.hpp"
#include "vigor/robot_gateway/gateway_core.hpp"
#include "vigor/robot_sim/arm_simulator.hpp"
#include "vigor/cell/cell_model.hpp"
#include "vigor/cell/turntable_drive.hpp"
#include "vigor/pose_servo/pose_servo_law.hpp"
#include "vigor/pose_servo/teach_window.hpp"
#include "vigor/sim_camera/eye_in_hand_view.hpp"
#include "vigor/edge_tracker/edge_tracker.hpp"
#include "vigor/edge_tracker/joint_motion.hpp"

namespace vigor::experiments {

class CellLoop {
 public:
  explicit CellLoop(const CellLoopConfig& config);

  // One control cycle, after every camera and tracker event due before it.
  void step();
  // Steps until `done` holds (checked after every cycle) or `timeout_s` of simulated time pass.
  bool run_until(const std::function<bool()>& done, double timeout_s);
  void run_for(double seconds);
  double now_s() const;

  // The operator's side (what `vigor op` sends).
  robot_gateway::GatewayCore& gateway() { return gateway_; }
  void request_turntable(double angle) { turntable_.request(angle); }
  // TEACH as pose_servo: the mean of the recent TRACKING poses (teach_window.hpp) becomes the
  // target; the window's refusal (nothing changed) otherwise, empty when taught.
  std::string teach();

  // What the cell reports.
  bool tracking() const { return tracking_; }
  bool has_target() const { return target_.has_value(); }
  bool servo_converged() const { return converged_; }  // the servo's flag for its last pose
  // The servo's last TRACKING pose (E) and the taught target (E_t), camera_from_object.
  const std::optional<Eigen::Isometry3d>& tracked_pose() const { return last_good_; }
  const std::optional<Eigen::Isometry3d>& target() const { return target_; }
  int frames() const { return frames_; }
  int lost_frames() const { return lost_frames_; }
  // Ground truth (the simulator's own joint positions and turntable).
  const kinematics::JointVector& true_joints() const { return arm_sim_.position(); }
  double turntable_angle() const { return turntable_.angle(); }
  double turntable_target() const { return turntable_.target(); }
  Eigen::Isometry3d base_from_flange() const;
  Eigen::Isometry3d base_from_camera() const;
  const kinematics::ArmModel& arm() const { return arm_; }
  const sim_camera::EyeInHandView& view() const { return view_; }
  const CellLoopConfig& config() const { return config_; }

 private:
  struct PendingFrame {
    int64_t due_ns;  // when its pose reaches the servo
    edge_tracker::TrackResult result;
  };
  struct PendingCommand {
    int64_t due_ns;
    kinematics::JointVector velocity;
    uint64_t echo;
  };
  void expose(int64_t t_ns);
  void deliver(const PendingFrame& frame);
  void controller_cycle();

  CellLoopConfig config_;
  kinematics::ArmModel arm_;
  cell::CellModel cell_;
  robot_sim::ArmSimulator arm_sim_;
  cell::TurntableDrive turntable_;
  robot_gateway::FakeClock clock_;
  robot_gateway::GatewayCore gateway_;
  sim_camera::EyeInHandView view_;
  edge_tracker::EdgeTracker tracker_;
  std::optional<edge_tracker::JointMotion> joint_motion_;  // as edge_tracker's joint_state_topic
  double last_turntable_angle_ = 0;

  const int64_t cycle_ns_, frame_ns_, frame_to_servo_ns_, command_latency_ns_;
  int64_t now_ns_ = 0;  // the last cycle's time
  int64_t joint_stamp_ns_ = 0;  // the newest joint state published (the servo's echo)
  int64_t next_exposure_ns_;
  uint64_t state_sequence_ = 0;
  uint64_t cycle_index_ = 0;
  std::optional<controller_link::Command> answer_;  // the gateway's Command for the last State
  std::deque<PendingCommand> pending_commands_;
  std::deque<PendingFrame> pending_frames_;

  bool tracking_ = false;
  bool converged_ = false;
  std::optional<Eigen::Isometry3d> last_good_;  // the servo's last TRACKING pose
  std::optional<Eigen::Isometry3d> target_;
  pose_servo::TeachWindow teach_window_{pose_servo::TeachWindowConfig{}};  // pose_servo's defaults
  int frames_ = 0, lost_frames_ = 0;
};

}  // namespace vigor::experiments
