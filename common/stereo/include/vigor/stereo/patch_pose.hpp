#pragma once
// The effector's pose from its control patches: in one camera from their pixels (PnP on the
// layout), or from their triangulated positions in the base frame (a rigid fit of the layout).
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/stereo/patch_layout.hpp"

namespace vigor::stereo {

struct PatchPose {
  Eigen::Isometry3d camera_from_flange = Eigen::Isometry3d::Identity();
  double rms_px = 0;
};

// The layout's pose in the camera from `pixels` of the patches `indices` (into the layout), at
// least 3 (4 without `guess`: with 3 the pose is ambiguous). Levenberg-Marquardt from `guess`,
// else SQPnP (then Levenberg-Marquardt when `refine`: SQPnP alone is enough to rank orderings); nullopt if it fails or a patch lands behind the camera.
std::optional<PatchPose> fit_patch_pose(const stereo::PatchLayout& layout,
                                        const geometry::CameraModel& camera,
                                        const std::vector<std::size_t>& indices,
                                        const std::vector<Eigen::Vector2d>& pixels,
                                        const std::optional<Eigen::Isometry3d>& guess,
                                        bool refine = true);

// base_from_flange that best maps the layout's patches `indices` onto `points` (least squares,
// Kabsch/Umeyama without scale), with the rms distance; nullopt with fewer than 3 points.
struct RigidFit {
  Eigen::Isometry3d base_from_flange = Eigen::Isometry3d::Identity();
  double rms_m = 0;
};
std::optional<RigidFit> fit_layout_to_points(const PatchLayout& layout,
                                             const std::vector<std::size_t>& indices,
                                             const std::vector<Eigen::Vector3d>& points);

}  // namespace vigor::stereo
