#pragma once
// The turntable as an axis: it steps, or turns at a bounded speed, to a requested angle. Driven by
// robot_sim's controller cycle (and by the experiments' in-process cell).

#include "vigor/cell/cell_model.hpp"

namespace vigor::cell {

class TurntableDrive {
 public:
  explicit TurntableDrive(const TurntableModel& table)
      : angle_(table.initial_angle), target_(table.initial_angle), speed_(table.speed) {}
  void request(double angle) { target_ = angle; }
  void step(double dt);
  double angle() const { return angle_; }
  double target() const { return target_; }

 private:
  double angle_, target_, speed_;  // rad, rad, rad/s (0: at once)
};

}  // namespace vigor::cell
