#pragma once
// Whether the workpiece has moved since the goal was computed: its targets' images compared with
// where they were then. The goal is only valid for the workpiece where it was; once it is seen
// elsewhere (the median target displaced by more than moved_px on `frames` consecutive pairs)
// the goal is withdrawn. While the effector hides most targets nothing is judged.
#include <array>
#include <cstddef>

#include "vigor/goal_transfer/goal_computation.hpp"

namespace vigor::goal_transfer {

struct WorkpieceMotionOptions {
  double moved_px = 1.0;
  std::size_t min_targets = 3;  // seen now and then, over both cameras, to judge at all
  int frames = 3;
};

struct WorkpieceVerdict {
  bool judged = false;  // enough targets in view
  bool moved = false;   // latched until reset()
  double median_px = 0;
};

class WorkpieceMonitor {
 public:
  explicit WorkpieceMonitor(WorkpieceMotionOptions options = {}) : options_(options) {}
  void reset(const std::array<PixelsById, 2>& targets_at_goal);
  WorkpieceVerdict update(const std::array<PixelsById, 2>& targets_now);

 private:
  WorkpieceMotionOptions options_;
  std::array<PixelsById, 2> at_goal_;
  int displaced_frames_ = 0;
  bool moved_ = false;
};

}  // namespace vigor::goal_transfer
