#pragma once
// The gateway's motion guards, each a small pure function so that each is tested alone, and
// their composition. Every guard scales the WHOLE joint-velocity vector by one factor in [0, 1]
// (the arm slows along its path instead of leaving it), except the acceleration limit, which
// limits the change of the vector by one factor (the change keeps its direction).

#include <cstdint>

#include "vigor/kinematics/types.hpp"

namespace vigor::robot_gateway {

using kinematics::JointVector;

// Bits of the active_limits field of RobotStatus (idl/vigor_msgs/RobotStatus.idl).
namespace limit {
constexpr uint32_t kVelocity = 1;
constexpr uint32_t kAcceleration = 2;
constexpr uint32_t kJointPosition = 4;
constexpr uint32_t kSingularity = 8;
constexpr uint32_t kDeadline = 16;
}  // namespace limit

struct SingularityGuardConfig {
  double slow = 17;               // condition number where slowing starts
  double halt = 30;               // ... where the arm halts
  double leaving_multiplier = 2;  // both thresholds x this when the condition number decreases
};

// 1 below `slow`, linear down to 0 at `halt` (0 below a scale of 0.02, so that the arm halts
// instead of creeping towards `halt` for ever), 0 beyond; with the thresholds multiplied when the
// motion leaves the singularity (condition_ahead < condition_now), so that the arm can be driven
// out of a pose where it halted (as MoveIt Servo does).
double singularity_scale(double condition_now, double condition_ahead,
                         const SingularityGuardConfig& config);

struct JointLimitGuardConfig {
  kinematics::JointLimits limits;  // positions and the gateway's joint speed limits
  JointVector deceleration;        // rad/s^2 the arm can brake at
  double slow_margin = 0.25;       // rad
  double halt_margin = 0.05;       // rad
};

// For each joint moving towards a limit, with d = distance to that limit minus halt_margin:
//   allowed = max(min(max_speed * clamp(d / (slow_margin - halt_margin), 0, 1), sqrt(2 a d)),
//                 creep)
// (a linear slow-down zone, never faster than what can still brake before the halt margin, and
// a creep of 0.01 rad/s so that the margin is reached instead of approached forever); the factor
// is min over those joints of allowed / |v|, 0 once a joint is at its margin. Joints moving away
// from their limit are never restrained, so the arm can always be backed out.
double joint_limit_scale(const JointVector& q, const JointVector& v,
                         const JointLimitGuardConfig& config);

// Last resort after the acceleration limit: scales v so that no joint crosses its halt margin
// during the next `dt` (the accel-limited command may lag the slow-down above by a cycle).
double joint_limit_backstop(const JointVector& q, const JointVector& v, double dt,
                            const JointLimitGuardConfig& config);

struct GuardSwitches {
  bool velocity = true, acceleration = true, joint_limits = true, singularity = true;
};

struct GuardedVelocity {
  JointVector qdot = JointVector::Zero();
  uint32_t active_limits = 0;  // limit:: bits
};

struct GuardInputs {
  JointVector desired;   // what the mode wants (screw, jog, move-to)
  JointVector q;         // measured joint positions
  JointVector previous;  // the command sent last cycle
  double dt = 0.004;     // s, controller cycle
  // Singularity guard, for Cartesian sources only (joint-space motions are unaffected by it):
  bool cartesian = false;
  double condition_now = 1;
  double condition_ahead = 1;
};

struct MotionGuardConfig {
  JointVector max_speed;     // rad/s
  JointVector acceleration;  // rad/s^2
  SingularityGuardConfig singularity;
  JointLimitGuardConfig joint_limits;
  GuardSwitches on;
};

// velocity saturation -> singularity -> joint limits -> acceleration -> joint-limit backstop.
GuardedVelocity apply_motion_guards(const GuardInputs& in, const MotionGuardConfig& config);

}  // namespace vigor::robot_gateway
