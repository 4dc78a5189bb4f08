#pragma once
// A diagnosis picture of one tracked frame: the visible model edges projected at the estimated
// pose (yellow), and the last frame's tracking nodes, green where the robust fit kept them
// (inliers), red where it rejected them.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include <vigor/geometry/camera_model.hpp>
#include <vigor/edge_tracker/model_segment.hpp>
#include <vigor/edge_tracker/pose_solver.hpp>

namespace vigor::track_tool {

struct OverlayInput {
  const cv::Mat& gray;
  const Eigen::Isometry3d& camera_from_object;
  const geometry::CameraModel& camera;
  const std::vector<edge_tracker::ModelSegment>& segments;
  const std::vector<edge_tracker::Measurement>& measurements;
  const std::vector<double>& weights;
  double inlier_weight = 0.5;  // as the tracker's quality.inlier_weight
};

cv::Mat draw_overlay(const OverlayInput& input);

}  // namespace vigor::track_tool
