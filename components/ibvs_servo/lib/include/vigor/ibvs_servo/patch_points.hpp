#pragma once
// Where the control patches are in the base frame, for the depths of the image Jacobian (paper
// §3.2 needs P in camera coordinates): triangulated from both cameras where both see a patch;
// with three or more triangulated, the layout is fitted to them rigidly and supplies the rest;
// with fewer, the effector's pose from one camera (PnP on the layout, from the last pose when
// there is one) gives them all.
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/stereo/patch_layout.hpp"

namespace vigor::ibvs_servo {

struct CameraPatches {
  const geometry::CameraModel* camera = nullptr;  // the calibrated model
  Eigen::Isometry3d camera_from_base = Eigen::Isometry3d::Identity();
  std::map<std::uint32_t, Eigen::Vector2d> pixels;  // as detected (distorted), by patch id
};

struct PatchPoints {
  std::map<std::uint32_t, Eigen::Vector3d> in_base;  // every patch of the layout when located
  std::optional<Eigen::Isometry3d> base_from_flange;
  std::string method;  // "stereo", "pnp <camera index>", or "" when not located
};

PatchPoints locate_patches(const std::vector<CameraPatches>& cameras,
                           const stereo::PatchLayout& layout,
                           const std::optional<Eigen::Isometry3d>& last_base_from_flange);

}  // namespace vigor::ibvs_servo
