#pragma once
// Teaching by showing (paper §2.4) stores the pose the tracker reports at the target. One frame's
// pose carries that frame's noise, and at a square-on view the noise along the weakly observed
// direction (a rotation about the image x axis traded against a y translation) is several times
// the servo's final spread: taught from one frame, every homing ends offset by that frame's
// error. The servo averages it out over its ~1 s time constant at the end, so the target is
// the mean of the last `frames` TRACKING poses, and only while they agree (the robot is still).
#include <Eigen/Geometry>
#include <deque>
#include <optional>
#include <string>

#include "vigor/geometry/pose_mean.hpp"

namespace vigor::pose_servo {

struct TeachWindowConfig {
  int frames = 50;                      // poses averaged (2 s at the camera's 25 Hz)
  int min_frames = 10;                  // fewer poses since tracking (re)started: TEACH is refused
  double max_rms_translation_m = 5e-4;  // spread of the window above which the robot moved
  double max_rms_rotation_rad = 1.745329e-3;  // 0.1 deg
};

struct TeachOutcome {
  std::optional<Eigen::Isometry3d> target;  // the mean pose, unless refused
  std::string refusal;                      // why not, when !target
  int frames = 0;                           // poses averaged
  geometry::PoseSpread spread;              // of those poses
};

class TeachWindow {
 public:
  // Throws std::invalid_argument naming the field if the config is out of range.
  explicit TeachWindow(const TeachWindowConfig& config);
  void add(const Eigen::Isometry3d& tracking_pose);
  // Tracking lost or stale: the poses before it may belong to another view or fixed point.
  void clear() { poses_.clear(); }
  TeachOutcome teach() const;
  int size() const { return static_cast<int>(poses_.size()); }

 private:
  TeachWindowConfig config_;
  std::deque<Eigen::Isometry3d> poses_;
};

}  // namespace vigor::pose_servo
