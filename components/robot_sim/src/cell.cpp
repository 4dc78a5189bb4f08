#include "vigor/robot_sim/cell.hpp"

#include <algorithm>

namespace vigor::robot_sim {

Eigen::Isometry3d base_from_camera(const kinematics::ArmModel& arm,
                                   const kinematics::JointVector& q, const CellGeometry& cell) {
  return arm.base_from_flange(q) * cell.camera_from_flange.inverse();
}

Eigen::Isometry3d base_from_part(const CellGeometry& cell, double turntable_angle,
                                 const Eigen::Isometry3d& turntable_from_part) {
  const double angle = cell.turntable ? turntable_angle : 0.0;
  return cell.base_from_turntable * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()) *
         turntable_from_part;
}

void Turntable::step(double dt) {
  if (speed_ <= 0) {
    angle_ = target_;
    return;
  }
  const double max_step = speed_ * dt;
  angle_ += std::clamp(target_ - angle_, -max_step, max_step);
}

}  // namespace vigor::robot_sim
