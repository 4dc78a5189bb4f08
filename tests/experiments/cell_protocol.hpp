#pragma once
// The operator's steps of components/eye_in_hand_demo/main.cpp (the eye-in-hand experiment, paper
// §2.5.2) on the in-process cell: wait for TRACKING, let the tracker settle, teach, move-to the
// start, arm, wait until the servo has reported convergence for 0.5 s, disarm, read the joints
// 0.3 s later. Each step that the demo would time out on throws std::runtime_error naming it.

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cell_loop.hpp"

namespace vigor::experiments {

struct HomingOptions {
  double timeout_s = 90;          // the demo's --timeout
  double converged_hold_s = 0.5;  // the demo: 25 consecutive converged reads, 20 ms apart
  // Servo on for this long after the demo's criterion before disarming (0: as the demo). The
  // criterion is met inside the servo's 0.1 mm / 0.05 deg band; servoing on brings the pose
  // down to the tracker's noise.
  double extra_servo_s = 0;
  double rest_s = 0.3;  // the demo reads the joints 300 ms after DISARM
};

struct HomingResult {
  bool converged = false;
  std::string stop_reason;  // the gateway's latched stop, if it faulted
  double seconds = 0;       // ARM to the demo's criterion, simulated (the demo's "seconds")
  kinematics::JointVector true_joints = kinematics::JointVector::Zero();
  kinematics::JointVector measured_joints = kinematics::JointVector::Zero();  // the gateway's
  Eigen::Isometry3d base_from_flange = Eigen::Isometry3d::Identity();         // true
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();         // true
};

// Flange pose difference of two joint vectors (the demo's measure of the error).
struct FlangeDifference {
  double mm = 0, deg = 0;
};
FlangeDifference flange_difference(const kinematics::ArmModel& arm,
                                   const kinematics::JointVector& a,
                                   const kinematics::JointVector& b);

// Waits for TRACKING (30 s), lets the tracker run `settle_s`, checks it still tracks, teaches.
void settle_and_teach(CellLoop& cell, double settle_s);
// MOVE_TO `q` (the gateway's trapezoid at move.speed_fraction), then TRACKING at the start.
void move_to(CellLoop& cell, const kinematics::JointVector& q);
// ARM, servo home, DISARM, rest.
HomingResult home(CellLoop& cell, const HomingOptions& options);

// The whole demo on a fresh cell, offsets from the taught joints in degrees (the demo's
// --offset-deg); the JSON has the fields of eye_in_hand_demo's result line.
nlohmann::json run_demo(CellLoop& cell, const std::vector<double>& offset_deg, double settle_s = 3);

}  // namespace vigor::experiments
