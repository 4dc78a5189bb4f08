#include "vigor/robot_sim/arm_simulator.hpp"

#include <algorithm>

namespace vigor::robot_sim {

using kinematics::JointVector;
using controller_link::ControllerStatus;

ArmSimulator::ArmSimulator(ArmSimulatorConfig config, const JointVector& initial_q)
    : config_(std::move(config)), q_(initial_q), rng_(config_.noise_seed) {}

JointVector ArmSimulator::measured_position() {
  if (config_.encoder_noise <= 0) return q_;
  JointVector m = q_;
  for (int i = 0; i < kinematics::kJointCount; ++i) m[i] += config_.encoder_noise * noise_(rng_);
  return m;
}

void ArmSimulator::start_stop(uint32_t fault_bits) {
  latched_faults_ |= fault_bits;
  command_.setZero();
  status_ = ControllerStatus::kStopping;
  ramp_ = kinematics::StopRamp(qdot_, config_.deceleration);
  ramp_time_ = 0;
}

void ArmSimulator::step(double dt, const CycleInput& in) {
  uint32_t cycle_faults = 0;
  fresh_ = in.command_on_time ? fresh_ + 1 : 0;
  missed_ = in.command_on_time ? 0 : missed_ + 1;
  applied_echo_ = 0;

  // Commands are taken only while waiting or running; a stopping or faulted arm ignores them.
  if (in.apply_velocity &&
      (status_ == ControllerStatus::kWaiting || status_ == ControllerStatus::kRunning)) {
    command_ = *in.apply_velocity;
    applied_echo_ = in.apply_echo;
    status_ = ControllerStatus::kRunning;
  }
  const bool idle = command_.isZero(0) && qdot_.isZero(0);
  if (status_ == ControllerStatus::kRunning && idle &&
      (in.client_lost || missed_ >= config_.watchdog_missed_cycles)) {
    // Nothing to stop: an idle stream that ends is not a fault (a gateway restart needs no
    // re-arm); the next stream starts from waiting, as after power-up.
    status_ = ControllerStatus::kWaiting;
  } else if (status_ == ControllerStatus::kRunning) {
    if (in.client_lost) {
      start_stop(controller_link::fault::kClientLost | (in.protocol_error ? controller_link::fault::kProtocolError : 0));
    } else if (missed_ >= config_.watchdog_missed_cycles) {
      start_stop(controller_link::fault::kWatchdog);
    }
  }

  switch (status_) {
    case ControllerStatus::kWaiting:
      qdot_.setZero();
      break;
    case ControllerStatus::kRunning:
      follow_command(dt, cycle_faults);
      break;
    case ControllerStatus::kStopping:
      ramp_time_ += dt;
      qdot_ = ramp_.velocity(ramp_time_);
      integrate(dt, cycle_faults);
      if (qdot_.isZero(0)) status_ = ControllerStatus::kFaulted;
      break;
    case ControllerStatus::kFaulted:
      qdot_.setZero();
      if (in.rearm_request && fresh_ >= config_.rearm_fresh_cycles) {
        status_ = ControllerStatus::kRunning;
        latched_faults_ = 0;
        command_.setZero();
      }
      break;
  }
  faults_ = latched_faults_ | cycle_faults;
}

void ArmSimulator::follow_command(double dt, uint32_t& cycle_faults) {
  JointVector target = command_;
  const double s = kinematics::saturation_factor(target, config_.limits.max_speed);
  if (s < 1.0) {
    target *= s;
    cycle_faults |= controller_link::fault::kSpeedClamped;
  }
  const JointVector next = kinematics::limit_change(qdot_, target, config_.acceleration * dt);
  if ((next - target).cwiseAbs().maxCoeff() > 1e-12) cycle_faults |= controller_link::fault::kAccelClamped;
  qdot_ = next;
  integrate(dt, cycle_faults);
}

void ArmSimulator::integrate(double dt, uint32_t& cycle_faults) {
  q_ += qdot_ * dt;
  for (int i = 0; i < kinematics::kJointCount; ++i) {
    const double lo = config_.limits.lower[i], hi = config_.limits.upper[i];
    if (q_[i] <= lo || q_[i] >= hi) {
      q_[i] = std::clamp(q_[i], lo, hi);
      // Hold the joint at its limit; motion away from it is still allowed.
      if ((q_[i] <= lo && qdot_[i] < 0) || (q_[i] >= hi && qdot_[i] > 0)) qdot_[i] = 0;
      cycle_faults |= controller_link::fault::kJointLimit;
    }
  }
}

}  // namespace vigor::robot_sim
