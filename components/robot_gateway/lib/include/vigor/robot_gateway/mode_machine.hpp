#pragma once
// The gateway's modes (as RobotStatus.mode), the latched stop reason and the rules for arm,
// disarm, jog, move-to and clear. It decides which motion source drives the arm; the sources
// (motion_source.hpp) only compute velocities and report events, which it acts on here.
//
//   DISCONNECTED --link up--> DISARMED (or FAULT when a stop reason is latched)
//   DISARMED --arm--> ARMED (screws followed)      DISARMED --jog--> JOGGING (deadman)
//   DISARMED --move_to--> MOVING (trapezoid)       MOVING --arrived--> DISARMED
//   ARMED|JOGGING|MOVING --disarm, deadman released--> STOPPING --at rest--> DISARMED
//   any --stop, deadline, refused screw while armed, move-to not arriving, controller fault,
//        link lost while moving--> latched stop reason, STOPPING --at rest--> FAULT
//   FAULT --clear (arm at rest; the controller is re-armed if it stopped)--> DISARMED
// A latched stop reason stays until clear(); arm, jog and move_to are refused while one is.
//
// Not thread-safe: GatewayCore calls it under its own lock. Nothing here allocates on a cycle
// where no mode changes (the controller link's thread calls it every cycle).
#include <cstdint>
#include <string>

#include "vigor/robot_gateway/clock.hpp"
#include "vigor/robot_gateway/motion_source.hpp"
#include "vigor/controller_link/protocol.hpp"

namespace vigor::robot_gateway {

// In RobotStatus.mode order (robot_gateway's main.cpp checks it against the generated enum).
enum class Mode { kDisconnected, kDisarmed, kArmed, kStopping, kJogging, kMoving, kFault };
std::string to_string(Mode mode);  // runtime::robot_mode_name: "DISARMED"

// Which source the mode lets drive the arm.
enum class Source { kNone, kScrew, kJog, kMoveTo, kStopRamp };

// The answer to an operator request or a screw.
struct Outcome {
  enum Kind { kAccepted, kIgnored, kRefused } kind = kAccepted;
  std::string reason;  // why it was ignored or refused
  bool accepted() const { return kind == kAccepted; }
};

// What the core must do after a transition.
struct Transition {
  bool start_ramp = false;    // a controlled stop began: ramp down from the last command sent
  bool command_void = false;  // the controller no longer acts on the last command sent
};

class ModeMachine {
 public:
  Mode mode() const { return mode_; }
  Source source() const;
  // Armed, jogging, moving or stopping: the arm may be in motion under our commands.
  bool moving() const;
  bool connected() const { return connected_; }
  bool have_state() const { return have_state_; }
  bool rearming() const { return rearming_; }
  const std::string& stop_reason() const { return stop_reason_; }
  uint32_t stop_limit_bits() const { return stop_limit_bits_; }  // limit:: bits of the cause
  controller_link::ControllerStatus controller_status() const { return controller_status_; }
  uint32_t controller_faults() const { return controller_faults_; }

  // Why `motion` (kArmed, kJogging or kMoving) cannot start now, "" if it can (arming an armed
  // gateway can: it is already done).
  std::string refusal(Mode motion) const;
  // Enters `motion` after refusal() said it may; false when already in it.
  bool start(Mode motion);

  Transition disarm();
  // Latches `reason` (the first one stays until clear()) and stops, after which the mode is
  // FAULT. `limit_bits` are reported as active until clear() (the deadline).
  Transition latch(const std::string& reason, uint32_t limit_bits = 0);
  // A screw was refused: a stop if the screws were being followed.
  Transition screw_refused(const std::string& reason);
  // `arm_at_rest`: the measured joint velocities are all below the at-rest threshold.
  Outcome clear(bool arm_at_rest, Nanoseconds now);
  // What the active source reported.
  Transition on_event(const MotionReport& report);

  // The controller link.
  void on_connected();
  Transition on_disconnected(const std::string& reason);
  Transition on_controller_state(controller_link::ControllerStatus status, uint32_t faults, Nanoseconds now);

 private:
  Transition begin_stop(Mode after);

  Mode mode_ = Mode::kDisconnected;
  Mode after_stop_ = Mode::kDisarmed;
  std::string stop_reason_;
  uint32_t stop_limit_bits_ = 0;
  bool connected_ = false;
  bool have_state_ = false;  // a State arrived since the link came up
  controller_link::ControllerStatus controller_status_ = controller_link::ControllerStatus::kWaiting;
  uint32_t controller_faults_ = 0;
  bool rearming_ = false;
  Nanoseconds rearm_deadline_{0};
};

// "watchdog, client lost" for the controller_link::fault bits.
std::string describe_controller_faults(uint32_t faults);

}  // namespace vigor::robot_gateway
