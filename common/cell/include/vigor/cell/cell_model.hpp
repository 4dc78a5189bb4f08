#pragma once
// The true geometry of the cell, in the robot base frame (the cell's world frame: the robot is
// mounted at its origin). Ground truth for the simulators (robot_sim, sim_camera, gige_sim) and
// for the experiments' figures; never what a controller believes (that is a calibration, declared
// by the process that uses it, e.g. the gateway's calibration.camera_from_flange).
//
//   camera_from_part(q, a) = camera_from_flange * base_from_flange(q)^-1 * base_from_part(a)
//   base_from_part(a)      = base_from_turntable * Rz(a) * turntable_from_part
//
// Without a turntable the angle is ignored: the part sits at base_from_turntable *
// turntable_from_part, and base_from_turntable is then just where the part's support is.

#include <Eigen/Geometry>

#include "vigor/kinematics/arm_model.hpp"

namespace vigor::cell {

struct TurntableModel {
  bool present = false;
  // Its z axis is the rotation axis, its origin on the table top.
  Eigen::Isometry3d base_from_turntable = Eigen::Isometry3d::Identity();
  double initial_angle = 0;  // rad
  double speed = 0;          // rad/s towards a requested angle; 0: steps at once
};

struct CellModel {
  Eigen::Isometry3d camera_from_flange = Eigen::Isometry3d::Identity();  // eye-in-hand mount
  TurntableModel turntable;
  Eigen::Isometry3d turntable_from_part = Eigen::Isometry3d::Identity();

  Eigen::Isometry3d base_from_camera(const kinematics::ArmModel& arm,
                                     const kinematics::JointVector& q) const;
  Eigen::Isometry3d base_from_part(double turntable_angle) const;
  Eigen::Isometry3d camera_from_part(const kinematics::ArmModel& arm,
                                     const kinematics::JointVector& q,
                                     double turntable_angle) const;
};

}  // namespace vigor::cell
