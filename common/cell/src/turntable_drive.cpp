#include "vigor/cell/turntable_drive.hpp"

#include <algorithm>

namespace vigor::cell {

void TurntableDrive::step(double dt) {
  if (speed_ <= 0) {
    angle_ = target_;
    return;
  }
  const double max_step = speed_ * dt;
  angle_ += std::clamp(target_ - angle_, -max_step, max_step);
}

}  // namespace vigor::cell
