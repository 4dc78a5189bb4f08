#pragma once
// The goal's maximum-likelihood refinement and its uncertainty, all measurements at once: both
// pairs' right cameras (the left ones fix the frames), H, the workpiece targets (reference frame,
// seen in all four images), the effector's patches at the taught pose (reference frame, seen in
// the reference pair) and at its current pose (current frame, seen in the current pair: they help
// fix the current cameras). The goal points are the taught patches carried by H into the current
// cameras; their covariance comes from the whole problem (the pseudo-inverse of J^T J, the frames'
// gauge left free), so that a weak epipolar geometry (few matches, a small spread) shows in the
// predicted sigma, not only H's own uncertainty.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "vigor/projective/goal_projection.hpp"
#include "vigor/projective/homogeneous.hpp"

namespace vigor::projective {

struct JointPair {  // one stereo pair: cameras (pixels <- its frame) and what they saw
  Matrix34 left = Matrix34::Zero(), right = Matrix34::Zero();
};

struct JointPoint {  // a point of one frame and its pixels in that frame's pair
  Eigen::Vector4d X = Eigen::Vector4d::Zero();
  Eigen::Vector2d x_left = Eigen::Vector2d::Zero(), x_right = Eigen::Vector2d::Zero();
};

struct JointTarget {  // a workpiece target: reference-frame point, seen in all four images
  Eigen::Vector4d X = Eigen::Vector4d::Zero();
  Eigen::Vector2d ref_left, ref_right, cur_left, cur_right;
};

struct JointInput {
  JointPair reference, current;
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  std::vector<JointTarget> targets;
  std::map<std::uint32_t, JointPoint> taught;  // the patches at the taught pose, by id
  std::vector<JointPoint> current_effector;    // the patches now (current frame)
  double floor_sigma_px = 0.01;
};

struct JointGoal {
  std::array<std::map<std::uint32_t, GoalPoint>, 2> points;  // current left, right
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  double rms_px = 0, sigma_px = 0;
};

JointGoal refine_goal_jointly(const JointInput& input);

}  // namespace vigor::projective
