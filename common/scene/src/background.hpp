#pragma once
// The textured table under the part: procedural clutter generated once from a seed, warped
// into the pinhole image each frame by the plane's homography.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <vigor/scene/renderer.hpp>

#include "canvas.hpp"

namespace vigor::scene::detail {

class TableBackground {
 public:
  explicit TableBackground(const BackgroundOptions& options);
  // CV_8U pinhole-size image of the table seen from camera_from_object (uniform grey where the
  // table is not), or an empty Mat if the background is uniform.
  cv::Mat render(const Eigen::Isometry3d& camera_from_object, const PinholeView& pinhole);

 private:
  BackgroundOptions options_;
  cv::Mat texture_;  // CV_8U
  cv::Mat mask_, result_;
};

}  // namespace vigor::scene::detail
