#pragma once
// A first pose for the tracker from >= 4 2-D/3-D correspondences (clicked or detected points):
// cv::solvePnP (SQPnP, then Levenberg-Marquardt refinement) on the undistorted rays, so every
// distortion model of the camera works.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include <vigor/geometry/camera_model.hpp>

namespace vigor::edge_tracker {

struct PnpResult {
  bool ok = false;
  std::string reason;  // why, when !ok
  Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();
  double rms_px = 0;   // reprojection error through the real camera
};

PnpResult pose_from_correspondences(const std::vector<Eigen::Vector2d>& pixels,
                                    const std::vector<Eigen::Vector3d>& points_object,
                                    const geometry::CameraModel& camera,
                                    double max_rms_px = 3.0);

}  // namespace vigor::edge_tracker
