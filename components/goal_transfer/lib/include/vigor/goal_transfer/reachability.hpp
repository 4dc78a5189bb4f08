#pragma once
// Whether the robot can reach a goal before the gateway may be armed for it. The goal is image
// points; where they put the effector is estimated with the rig's Euclidean calibration (the only
// place the goal transfer uses it, and only for this check: a re-pointed rig's stale calibration
// shifts the estimate by a few centimetres, which the margins allow for): each patch triangulated
// from its two goal pixels, the layout fitted to them, the flange pose solved for the joints
// from the current ones, and those joints checked against the limits with a margin.
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>

#include "vigor/goal_transfer/goal_computation.hpp"
#include "vigor/kinematics/arm_model.hpp"
#include "vigor/stereo/patch_layout.hpp"
#include "vigor/stereo/triangulation.hpp"

namespace vigor::goal_transfer {

struct ReachabilityOptions {
  double joint_margin_rad = 0.05;  // the goal's joints at least this far inside every limit
  double max_fit_rms_m = 0.01;     // the layout must fit the triangulated goal patches this well
};

struct Reachability {
  bool reachable = false;
  std::string reason;                                                  // why not
  Eigen::Isometry3d base_from_flange = Eigen::Isometry3d::Identity();  // the goal, estimated
  std::optional<kinematics::JointVector> joints;
};

// goal_pixels: detected (distorted) pixels per camera, by patch id; views: the calibrated
// cameras, same order.
Reachability check_reachability(const std::array<PixelsById, 2>& goal_pixels,
                                const std::array<stereo::CameraView, 2>& views,
                                const stereo::PatchLayout& layout, const kinematics::ArmModel& arm,
                                const kinematics::JointVector& current,
                                const ReachabilityOptions& options = {});

}  // namespace vigor::goal_transfer
