#pragma once
// The fixed geometry of the simulated cell around the arm: the eye-in-hand camera mount and the
// optional turntable under the part. Ground truth for the renderer (sim_camera); the gateway has
// its own, possibly wrong, copy of the camera mount as a parameter (paper §2.6).

#include <Eigen/Geometry>

#include "vigor/kinematics/arm_model.hpp"

namespace vigor::robot_sim {

struct CellGeometry {
  Eigen::Isometry3d camera_from_flange = Eigen::Isometry3d::Identity();
  bool turntable = false;
  // The turntable frame: its z axis is the rotation axis, its origin on the table top.
  Eigen::Isometry3d base_from_turntable = Eigen::Isometry3d::Identity();
};

// base_from_flange(q) * camera_from_flange^-1.
Eigen::Isometry3d base_from_camera(const kinematics::ArmModel& arm,
                                   const kinematics::JointVector& q, const CellGeometry& cell);

// base_from_turntable * Rz(angle) * turntable_from_part (the part rides on the table; without a
// turntable the angle is ignored and the part sits at base_from_turntable * turntable_from_part).
Eigen::Isometry3d base_from_part(const CellGeometry& cell, double turntable_angle,
                                 const Eigen::Isometry3d& turntable_from_part);

// A turntable that steps (or turns at a bounded speed) to a requested angle.
class Turntable {
 public:
  Turntable(double angle, double speed) : angle_(angle), target_(angle), speed_(speed) {}
  void request(double angle) { target_ = angle; }
  void step(double dt);
  double angle() const { return angle_; }
  double target() const { return target_; }

 private:
  double angle_, target_, speed_;  // rad, rad, rad/s (0: at once)
};

}  // namespace vigor::robot_sim
