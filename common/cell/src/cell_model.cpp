#include "vigor/cell/cell_model.hpp"

namespace vigor::cell {

Eigen::Isometry3d CellModel::base_from_camera(const kinematics::ArmModel& arm,
                                              const kinematics::JointVector& q) const {
  return arm.base_from_flange(q) * camera_from_flange.inverse();
}

Eigen::Isometry3d CellModel::base_from_part(double turntable_angle) const {
  const double angle = turntable.present ? turntable_angle : 0.0;
  return turntable.base_from_turntable * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()) *
         turntable_from_part;
}

Eigen::Isometry3d CellModel::camera_from_part(const kinematics::ArmModel& arm,
                                              const kinematics::JointVector& q,
                                              double turntable_angle) const {
  return base_from_camera(arm, q).inverse() * base_from_part(turntable_angle);
}

}  // namespace vigor::cell
