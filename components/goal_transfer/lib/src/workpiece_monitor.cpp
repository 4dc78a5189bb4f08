#include "vigor/goal_transfer/workpiece_monitor.hpp"

#include <algorithm>
#include <vector>

namespace vigor::goal_transfer {

void WorkpieceMonitor::reset(const std::array<PixelsById, 2>& targets_at_goal) {
  at_goal_ = targets_at_goal;
  displaced_frames_ = 0;
  moved_ = false;
}

WorkpieceVerdict WorkpieceMonitor::update(const std::array<PixelsById, 2>& targets_now) {
  std::vector<double> shifts;
  for (std::size_t c = 0; c < 2; ++c) {
    for (const auto& [id, px] : targets_now[c]) {
      const auto it = at_goal_[c].find(id);
      if (it != at_goal_[c].end()) shifts.push_back((px - it->second).norm());
    }
  }
  WorkpieceVerdict v;
  v.moved = moved_;
  if (shifts.size() < options_.min_targets) return v;
  v.judged = true;
  // The median: a target the effector half hides, or one mis-read, does not move the workpiece.
  std::nth_element(shifts.begin(), shifts.begin() + static_cast<std::ptrdiff_t>(shifts.size() / 2),
                   shifts.end());
  v.median_px = shifts[shifts.size() / 2];
  displaced_frames_ = v.median_px > options_.moved_px ? displaced_frames_ + 1 : 0;
  if (displaced_frames_ >= options_.frames) moved_ = true;
  v.moved = moved_;
  return v;
}

}  // namespace vigor::goal_transfer
