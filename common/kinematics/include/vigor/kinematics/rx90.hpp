#pragma once
// The Staubli RX90 with NOMINAL figures from public sources (data sheets and the modified-DH
// example of Khalil & Dombre), not a calibrated arm:
//
//   i   alpha_{i-1}  a_{i-1}   d_i    theta_i (DH) at Staubli zero
//   1      0          0       0.42         0
//   2     90 deg      0       0           +90 deg
//   3      0         0.45     0           -90 deg
//   4    -90 deg      0       0.45         0
//   5     90 deg      0       0            0
//   6    -90 deg      0       0            0
//   flange: 0.085 m along z_6 (some sources give 0.10 m)
//
// Frame 0 is the base mounting plane, so d_1 = 0.42 m is the shoulder height. Staubli's zero has
// the arm straight up (a singular pose): with the DH zero the upper arm would be horizontal and
// the forearm vertical, hence theta_2 = q_2 + 90 deg and theta_3 = q_3 - 90 deg. At q = 0 the
// flange is at (0, 0, 0.42 + 0.45 + 0.45 + 0.085) = (0, 0, 1.405) m with the base orientation;
// at q = (0, -90, 0, 0, 0, 0) deg the arm is stretched along +x, flange at (0.985, 0, 0.42) m.
// Joint directions follow the DH axes (the real controller's sign of each axis is not in the
// public sources we used). The real wrist couples axes 5 and 6 at motor level; that coupling is
// the controller's business and is not modelled: q here is the joint (not motor) vector.
//
// Joint limits (deg): +-160, +-137.5, +-142.5, +-270, -105/+120, +-270.
// Maximum joint speeds (deg/s): 356, 356, 296, 409, 480, 1125.

#include "vigor/kinematics/arm_model.hpp"

namespace vigor::kinematics {

struct Rx90Geometry {
  double shoulder_height = 0.42;  // m, d_1
  double arm_length = 0.45;       // m, a_2 (Khalil-Kleinfinger d3)
  double forearm_length = 0.45;   // m, d_4 (Khalil-Kleinfinger r4)
  double flange_offset = 0.085;   // m along z_6
};

ArmDescription rx90_description(const Rx90Geometry& geometry = {});
inline ArmModel rx90_model(const Rx90Geometry& geometry = {}) {
  return ArmModel(rx90_description(geometry));
}

// The default start of the simulator: q = (0, -25, -110, 0, -45, 0) deg puts the flange at
// (0.508, 0, 0.425) m with its z axis pointing straight down, Jacobian condition number 6.2 (the
// lowest of the tool-down poses in front of the robot on a 5 deg grid). Negative q2 leans the
// arm forward (+x), negative q3 bends the forearm down in front.
JointVector rx90_ready_joints();

double deg(double degrees);  // degrees -> radians

}  // namespace vigor::kinematics
