#pragma once
// The controller's arm, one fixed cycle at a time, without sockets or clocks (the server feeds
// it), so that its watchdog and limits are tested deterministically.
//
// Status (controller_link::ControllerStatus):
//   waiting  --first on-time command-->  running
//   running  --N cycles in a row without an on-time command, or the client lost-->  stopping
//   running, at rest with a zero command --the same-->  waiting (nothing to stop, no fault)
//   stopping --velocity ramped to zero at the stop deceleration-->  faulted
//   faulted  --re-arm request (see below)-->  running
// Re-arm rule: a Command with command_flag::kRearm is honoured only when (1) the last
// `rearm_fresh_cycles` cycles each had an on-time Command (a fresh stream), (2) that Command's
// velocities are all zero and (3) the arm is at rest. Anything else keeps the arm faulted.
// In running, the held command (the last one applied; it persists through up to N-1 missed
// cycles) is scaled into the speed limits (one factor, direction kept), its change limited by
// the acceleration limit (one factor), then integrated; a joint reaching a position limit is held
// there with zero velocity.

#include <cstdint>
#include <optional>
#include <random>

#include "vigor/kinematics/arm_model.hpp"
#include "vigor/kinematics/motion_limits.hpp"
#include "vigor/controller_link/protocol.hpp"

namespace vigor::robot_sim {

struct ArmSimulatorConfig {
  kinematics::JointLimits limits;        // position and (already scaled) speed limits
  kinematics::JointVector acceleration;  // rad/s^2
  kinematics::JointVector deceleration;  // rad/s^2, watchdog stop
  int watchdog_missed_cycles = 5;
  int rearm_fresh_cycles = 5;
  double encoder_noise = 0;  // rad
  unsigned noise_seed = 1;
};

// What arrived for one cycle.
struct CycleInput {
  bool command_on_time = false;  // a Command echoing the previous State's sequence arrived
  // The command due to be applied this cycle (after the configured latency), if a new one is.
  std::optional<kinematics::JointVector> apply_velocity;
  uint64_t apply_echo = 0;      // its state_sequence
  bool rearm_request = false;   // the on-time Command carried kRearm with zero velocities
  bool client_lost = false;     // the connection dropped (or was dropped) this cycle
  bool protocol_error = false;  // ... because the client sent a frame the decoder refused
};

class ArmSimulator {
 public:
  ArmSimulator(ArmSimulatorConfig config, const kinematics::JointVector& initial_q);

  // Advances one cycle of `dt` seconds.
  void step(double dt, const CycleInput& input);

  controller_link::ControllerStatus status() const { return status_; }
  uint32_t faults() const { return faults_; }
  const kinematics::JointVector& position() const { return q_; }  // true position
  const kinematics::JointVector& velocity() const { return qdot_; }
  kinematics::JointVector measured_position();  // with encoder noise
  const kinematics::JointVector& held_command() const { return command_; }
  uint64_t applied_echo() const { return applied_echo_; }
  int missed_cycles() const { return missed_; }

 private:
  void start_stop(uint32_t fault_bits);
  void follow_command(double dt, uint32_t& cycle_faults);
  void integrate(double dt, uint32_t& cycle_faults);

  ArmSimulatorConfig config_;
  kinematics::JointVector q_, qdot_ = kinematics::JointVector::Zero();
  kinematics::JointVector command_ = kinematics::JointVector::Zero();
  controller_link::ControllerStatus status_ = controller_link::ControllerStatus::kWaiting;
  uint32_t latched_faults_ = 0;
  uint32_t faults_ = 0;
  uint64_t applied_echo_ = 0;
  int missed_ = 0;
  int fresh_ = 0;
  kinematics::StopRamp ramp_;
  double ramp_time_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace vigor::robot_sim
