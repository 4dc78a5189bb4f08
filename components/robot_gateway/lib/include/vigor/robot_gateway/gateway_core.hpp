#pragma once
// Everything the robot gateway decides, without DDS and without sockets: it is fed screws,
// operator requests and controller States, and answers each State with one Command.
//
// The mode machine (mode_machine.hpp: modes, latched stop, arm/disarm/clear rules) chooses the
// motion source that drives the arm: screws when armed (screw_source.hpp), the operator's jog
// (jog_source.hpp), a move-to (move_to_source.hpp) or a controlled stop (stop_ramp_source.hpp).
// Each cycle the active source computes a joint velocity and may report an event (a missed
// deadline, an arrival) that the mode machine acts on; the core only wires them. Every mode's
// joint velocities go through the motion guards (motion_guards.hpp); controlled stops ramp down
// along the path at limits.stop_deceleration.
//
// Thread-safe: DDS callbacks and the controller client may call it concurrently (one lock; the
// controller link's cycle allocates only on a change of mode).
#include <mutex>
#include <string>

#include "vigor/controller_link/protocol.hpp"
#include "vigor/robot_gateway/clock.hpp"
#include "vigor/robot_gateway/gateway_parameters.hpp"
#include "vigor/robot_gateway/jog_source.hpp"
#include "vigor/robot_gateway/mode_machine.hpp"
#include "vigor/robot_gateway/motion_guards.hpp"
#include "vigor/robot_gateway/move_to_source.hpp"
#include "vigor/robot_gateway/round_trip.hpp"
#include "vigor/robot_gateway/screw_mapper.hpp"
#include "vigor/robot_gateway/screw_source.hpp"
#include "vigor/robot_gateway/stop_ramp_source.hpp"
#include "vigor/runtime/priority_inheriting_mutex.hpp"

namespace vigor::robot_gateway {

struct GatewayStatus {
  Mode mode = Mode::kDisconnected;
  bool controller_connected = false;
  controller_link::ControllerStatus controller_status = controller_link::ControllerStatus::kWaiting;
  uint32_t controller_faults = 0;  // controller_link::fault bits
  uint32_t active_limits = 0;      // limit:: bits, this cycle
  std::string stop_reason;         // latched until clear()
  double jacobian_condition = 0;
  double command_age_ms = -1;  // age of the last accepted screw, -1 when none
  uint64_t commands_refused = 0;
  uint64_t screws_stale = 0;  // arrived later than screw.max_round_trip_ms after their echo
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
  // A controlled stop, latched with `reason` as it is (an interlock that fell while armed).
  Outcome stop_because(const std::string& reason);
  Outcome clear();
  Outcome jog_joints(const JointVector& velocity);  // rad/s; repeat to keep moving (deadman)
  Outcome jog_cartesian(const Twist& base_twist);   // flange twist in the base frame; repeat
  Outcome move_to(const JointVector& goal);         // rad

  // robot/joint_state stamped `stamp_ns` was published now: a screw echoing it is timed by it.
  void joint_state_published(int64_t stamp_ns);
  // The longest round trip of a screw since the last call, ms (-1: none).
  double take_round_trip_max_ms();

  // The controller link.
  void on_connected(uint32_t cycle_period_ns);
  void on_disconnected(const std::string& reason);
  controller_link::Command on_state(uint64_t state_sequence, const controller_link::State& state);

  GatewayStatus status() const;
  GatewayJointState joint_state() const;
  const GatewayParameters& parameters() const { return params_; }

 private:
  void apply(const Transition& t);  // after the mode machine acted
  Outcome refuse_screw(const std::string& reason);
  // "" or why `screw` is too old to act on (screw.max_round_trip_ms).
  std::string staleness(const ScrewInput& screw, Nanoseconds now);
  MotionDemand drive(Source source, Nanoseconds now) const;  // what `source` wants this cycle
  MotionDemand demand(Nanoseconds now);  // the active source's, its event acted on
  GuardedVelocity guarded(const MotionDemand& demand) const;

  const GatewayParameters params_;
  const Clock& clock_;
  const ScrewMapper mapper_;
  const MotionGuardConfig guards_;
  mutable runtime::PriorityInheritingMutex mutex_;  // shared with the real-time link thread

  ModeMachine modes_;
  ScrewSource screw_;
  JogSource jog_;
  MoveToSource move_;
  StopRampSource ramp_;

  double nominal_dt_ = 0.004;
  GatewayJointState joints_;  // from the latest controller State
  double dt_ = 0.004;
  JointVector last_command_ = JointVector::Zero();
  uint64_t last_command_time_ns_ = 0;  // controller time of the State last_command_ answered
  uint32_t active_limits_ = 0;
  double condition_ = 0;
  uint64_t refused_ = 0;
  RoundTripClock round_trips_;
  uint64_t stale_ = 0;
  Nanoseconds round_trip_max_{-1};
  Nanoseconds last_refusal_log_{0};
  uint64_t refusals_since_log_ = 0;
};

}  // namespace vigor::robot_gateway
