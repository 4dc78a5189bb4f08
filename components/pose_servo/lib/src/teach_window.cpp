#include "vigor/pose_servo/teach_window.hpp"

#include <spdlog/fmt/fmt.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace vigor::pose_servo {

TeachWindow::TeachWindow(const TeachWindowConfig& config) : config_(config) {
  if (config.frames < 1) throw std::invalid_argument("teach.window_frames must be >= 1");
  if (config.min_frames < 1 || config.min_frames > config.frames) {
    throw std::invalid_argument("teach.min_frames must be in [1, teach.window_frames]");
  }
  if (!(config.max_rms_translation_m > 0) || !(config.max_rms_rotation_rad > 0)) {
    throw std::invalid_argument("teach.max_rms_mm and teach.max_rms_deg must be > 0");
  }
}

void TeachWindow::add(const Eigen::Isometry3d& tracking_pose) {
  poses_.push_back(tracking_pose);
  while (static_cast<int>(poses_.size()) > config_.frames) poses_.pop_front();
}

TeachOutcome TeachWindow::teach() const {
  TeachOutcome out;
  out.frames = size();
  if (out.frames < config_.min_frames) {
    out.refusal = fmt::format("{} TRACKING poses since tracking started, {} needed", out.frames,
                              config_.min_frames);
    return out;
  }
  out.spread =
      geometry::spread_about_mean(std::vector<Eigen::Isometry3d>(poses_.begin(), poses_.end()));
  constexpr double kDeg = std::numbers::pi / 180;
  if (out.spread.rms_translation_m > config_.max_rms_translation_m ||
      out.spread.rms_rotation_rad > config_.max_rms_rotation_rad) {
    out.refusal = fmt::format(
        "the pose moved over the last {} frames (rms {:.3f} mm, {:.3f} deg; limits {:.3f} mm, "
        "{:.3f} deg): hold the robot still",
        out.frames, out.spread.rms_translation_m * 1e3, out.spread.rms_rotation_rad / kDeg,
        config_.max_rms_translation_m * 1e3, config_.max_rms_rotation_rad / kDeg);
    return out;
  }
  out.target = out.spread.mean;
  return out;
}

}  // namespace vigor::pose_servo
