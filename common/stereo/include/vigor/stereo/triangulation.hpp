#pragma once
// A point seen by two (or more) calibrated cameras, located in the base frame: the linear
// (DLT) solution on the undistorted rays, then Gauss-Newton on the reprojection error in pixels,
// the error the detector's precision is stated in.
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "vigor/geometry/camera_model.hpp"

namespace vigor::stereo {

struct CameraView {
  const geometry::CameraModel* camera = nullptr;
  Eigen::Isometry3d camera_from_base = Eigen::Isometry3d::Identity();
};

struct Triangulated {
  Eigen::Vector3d point_in_base = Eigen::Vector3d::Zero();
  double rms_px = 0;  // reprojection residual over the views
};

// nullopt with fewer than 2 views, rays (nearly) parallel, or the point behind a camera.
std::optional<Triangulated> triangulate(const std::vector<CameraView>& views,
                                        const std::vector<Eigen::Vector2d>& pixels);

}  // namespace vigor::stereo
