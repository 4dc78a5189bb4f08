#include "vigor/kinematics/rx90.hpp"

#include <numbers>

namespace vigor::kinematics {

double deg(double degrees) { return degrees * std::numbers::pi / 180.0; }

ArmDescription rx90_description(const Rx90Geometry& g) {
  ArmDescription arm;
  arm.name = "staubli_rx90";
  // Rows: alpha_{i-1}, a_{i-1}, d_i, theta_i - q_i (see rx90.hpp for the table and its sources).
  arm.rows = {{
      {0.0, 0.0, g.shoulder_height, 0.0},
      {deg(90), 0.0, 0.0, deg(90)},
      {0.0, g.arm_length, 0.0, deg(-90)},
      {deg(-90), 0.0, g.forearm_length, 0.0},
      {deg(90), 0.0, 0.0, 0.0},
      {deg(-90), 0.0, 0.0, 0.0},
  }};
  arm.flange_offset = g.flange_offset;
  arm.limits.lower << deg(-160), deg(-137.5), deg(-142.5), deg(-270), deg(-105), deg(-270);
  arm.limits.upper << deg(160), deg(137.5), deg(142.5), deg(270), deg(120), deg(270);
  arm.limits.max_speed << deg(356), deg(356), deg(296), deg(409), deg(480), deg(1125);
  return arm;
}

JointVector rx90_ready_joints() {
  JointVector q;
  q << deg(0), deg(-25), deg(-110), deg(0), deg(-45), deg(0);
  return q;
}

}  // namespace vigor::kinematics
