#pragma once
// Everything the robot gateway decides, without DDS and without sockets: it is fed screws,
// operator requests and controller States, and answers each State with one Command.
//
// Modes (as RobotStatus.mode):
//   disconnected --link up--> disarmed (or fault when a stop reason is latched)
//   disarmed --arm--> armed (screws followed)      disarmed --jog--> jogging (deadman)
//   disarmed --move_to--> moving (trapezoid)       moving --arrived--> disarmed
//   armed|jogging|moving --disarm, deadman released--> stopping --at rest--> disarmed
//   any --stop, deadline, refused screw while armed, controller fault, link lost while moving-->
//        latched stop reason, stopping --at rest--> fault
//   fault --clear (arm at rest; the controller is re-armed if it stopped)--> disarmed
// A latched stop reason stays until clear(); arm, jog and move_to are refused while one is.
// Every mode's joint velocities go through the motion guards (motion_guards.hpp); controlled
// stops ramp down along the path at limits.stop_deceleration.
//
// Thread-safe: DDS callbacks and the controller client may call it concurrently.

#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "vigor/gateway/clock.hpp"
#include "vigor/gateway/gateway_parameters.hpp"
#include "vigor/gateway/motion_guards.hpp"
#include "vigor/gateway/screw_mapper.hpp"
#include "vigor/kinematics/motion_limits.hpp"
#include "vigor/link/protocol.hpp"

namespace vigor::gateway {

enum class Mode { kDisconnected, kDisarmed, kArmed, kStopping, kJogging, kMoving, kFault };
std::string to_string(Mode mode);

struct ScrewInput {
  std::string frame_id;
  Twist twist = Twist::Zero();  // (v, w), the camera's body twist
};

struct Outcome {
  enum Kind { kAccepted, kIgnored, kRefused } kind = kAccepted;
  std::string reason;  // why it was ignored or refused
  bool accepted() const { return kind == kAccepted; }
};

struct GatewayStatus {
  Mode mode = Mode::kDisconnected;
  bool controller_connected = false;
  link::ControllerStatus controller_status = link::ControllerStatus::kWaiting;
  uint32_t controller_faults = 0;  // link::fault bits
  uint32_t active_limits = 0;      // limit:: bits, this cycle
  std::string stop_reason;         // latched until clear()
  double jacobian_condition = 0;
  double command_age_ms = -1;  // age of the last accepted screw, -1 when none
  uint64_t commands_refused = 0;
  bool rearming_controller = false;
};

struct GatewayJointState {
  uint64_t cycle_index = 0;
  uint64_t controller_time_ns = 0;  // the controller's cycle timestamp
  int64_t received_ns = 0;          // gateway clock when the State was handled
  JointVector position = JointVector::Zero();
  JointVector velocity = JointVector::Zero();
  JointVector commanded = JointVector::Zero();
  double turntable_angle = 0;
};

class GatewayCore {
 public:
  GatewayCore(const GatewayParameters& params, const Clock& clock);

  // Inputs.
  Outcome submit_screw(const ScrewInput& screw);
  Outcome arm();
  Outcome disarm();
  Outcome stop(const std::string& reason);
  Outcome clear();
  Outcome jog_joints(const JointVector& velocity);  // rad/s; repeat to keep moving (deadman)
  Outcome jog_cartesian(const Twist& base_twist);   // flange twist in the base frame; repeat
  Outcome move_to(const JointVector& goal);         // rad
  Outcome store_position(const std::string& name);  // the current measured joints
  Outcome move_to_stored(const std::string& name);
  std::optional<JointVector> stored_position(const std::string& name) const;

  // The controller link.
  void on_connected(uint32_t cycle_period_ns);
  void on_disconnected(const std::string& reason);
  link::Command on_state(uint64_t state_sequence, const link::State& state);

  GatewayStatus status() const;
  GatewayJointState joint_state() const;
  const GatewayParameters& parameters() const { return params_; }

 private:
  bool moving_mode() const;
  void latch(const std::string& reason, uint32_t limit_bits = 0);
  void begin_stop(Mode after);
  Outcome refuse(const std::string& reason);
  std::string motion_refusal() const;  // why a motion request cannot start now ("" if it can)
  JointVector desired_velocity(bool& cartesian, double& condition_now, double& condition_ahead,
                               uint32_t& limits);
  Twist saturate_twist(const Twist& t, double max_linear, double max_angular,
                       bool& saturated) const;
  double seconds_since(uint64_t controller_ns) const;

  const GatewayParameters params_;
  const Clock& clock_;
  ScrewMapper mapper_;
  MotionGuardConfig guards_;
  mutable std::mutex mutex_;

  Mode mode_ = Mode::kDisconnected;
  Mode after_stop_ = Mode::kDisarmed;
  std::string stop_reason_;
  uint32_t stop_limit_bits_ = 0;  // limit bits of the cause of the current stop (deadline)
  bool connected_ = false;
  double nominal_dt_ = 0.004;

  // Latest controller state.
  bool have_state_ = false;
  GatewayJointState joints_;
  link::ControllerStatus controller_status_ = link::ControllerStatus::kWaiting;
  uint32_t controller_faults_ = 0;
  double dt_ = 0.004;
  bool rearming_ = false;
  Nanoseconds rearm_deadline_{0};

  // Mode data.
  Twist screw_ = Twist::Zero();
  std::optional<Nanoseconds> screw_time_;
  Nanoseconds armed_time_{0};
  struct Jog {
    bool cartesian = false;
    JointVector joints = JointVector::Zero();
    Twist twist = Twist::Zero();
    Nanoseconds time{0};
  } jog_;
  kinematics::JointTrapezoid move_;
  uint64_t move_start_ns_ = 0;
  kinematics::StopRamp ramp_;
  uint64_t ramp_start_ns_ = 0;

  JointVector last_command_ = JointVector::Zero();
  uint64_t last_command_time_ns_ = 0;  // controller time of the State last_command_ answered
  uint32_t active_limits_ = 0;
  double condition_ = 0;
  uint64_t refused_ = 0;
  Nanoseconds last_refusal_log_{0};
  uint64_t refusals_since_log_ = 0;
  std::map<std::string, JointVector> stored_;
};

// "watchdog, client lost" for the link::fault bits.
std::string describe_controller_faults(uint32_t faults);

}  // namespace vigor::gateway
