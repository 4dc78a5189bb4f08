#pragma once
// What a motion source (screw_source.hpp, jog_source.hpp, move_to_source.hpp,
// stop_ramp_source.hpp) gives the core each cycle: the joint velocity it wants, before the motion
// guards, and an event for the mode machine. A source never changes the mode itself: a missed
// deadline or an arrival is reported, and the mode machine decides.
#include <cstdint>
#include <string>

#include "vigor/robot_gateway/screw_mapper.hpp"

namespace vigor::robot_gateway {

enum class MotionEvent {
  kNone,
  kDeadlineMissed,   // screw: no valid screw within the deadline (latches a stop)
  kDeadmanReleased,  // jog: no jog request within the deadman time (stops, nothing latched)
  kArrived,          // move-to: at the goal
  kNotArrived,       // move-to: not at the goal within the settle time (latches a stop)
  kAtRest,           // stop ramp: the command reached zero
};

struct MotionReport {
  MotionEvent event = MotionEvent::kNone;
  std::string detail;  // the stop reason of an event that latches one ("" otherwise)
};

struct MotionDemand {
  JointVector qdot = JointVector::Zero();  // rad/s; zero with every event
  // A Cartesian source's singularity inputs (joint-space motions are unaffected by that guard).
  bool cartesian = false;
  double condition_now = 0;
  double condition_ahead = 0;  // a short look-ahead along qdot
  uint32_t limits = 0;         // limit:: bits the source applied itself (screw saturation)
  MotionReport report;
};

// The factor in (0, 1] that brings a twist within both speeds, direction kept.
double twist_scale(const Twist& t, double max_linear, double max_angular);

// A demand from a damped least-squares solution, with the condition number now and a little
// ahead, so that the singularity guard can tell approaching from leaving.
MotionDemand cartesian_demand(const ScrewMapper& mapper, const JointVector& q,
                              const DlsSolution& solution);

// Seconds from `start_ns` to `now_ns`, both on the controller's clock.
inline double controller_seconds(uint64_t start_ns, uint64_t now_ns) {
  return static_cast<double>(now_ns - start_ns) * 1e-9;
}

}  // namespace vigor::robot_gateway
