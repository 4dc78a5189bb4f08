#pragma once
// The goal of the fixed-stereo servo from two stereo observations of the workpiece (paper §3.3,
// Fig. 6): the reference pair, taken at the taught position (workpiece targets and the
// effector's control patches), and the current pair (the workpiece wherever it now is, the
// effector anywhere). Each pair is reconstructed projectively on its own (two_view.hpp), the
// workpiece targets give the 4x4 homography H between the reconstructions
// (space_homography.hpp), and the effector's reference points, carried by H, are back-projected
// into the current cameras: the goal image points s*, each with its predicted sigma. No
// Euclidean calibration is used: a rig re-pointed between the two pairs changes nothing.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "vigor/projective/goal_projection.hpp"
#include "vigor/projective/space_homography.hpp"
#include "vigor/projective/two_view.hpp"

namespace vigor::goal_transfer {

using PixelsById = std::map<std::uint32_t, Eigen::Vector2d>;

// One stereo pair, as detected: index 0 the left camera, 1 the right.
struct StereoObservation {
  std::array<PixelsById, 2> targets;   // the workpiece's coded targets
  std::array<PixelsById, 2> effector;  // the effector's control patches
};

struct GoalOptions {
  projective::TwoViewOptions two_view;
  projective::SpaceHomographyOptions homography;
  double max_sigma_px = 0.5;  // a goal point predicted less precise than this is refused
  // The targets H is computed from (empty: every target seen in all four images).
  std::set<std::uint32_t> use_targets;
};

struct Goal {
  std::array<std::map<std::uint32_t, projective::GoalPoint>, 2> points;  // camera -> patch id
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  std::vector<std::uint32_t> targets_used;          // H's inliers
  std::size_t targets_offered = 0;                  // seen in all four images (and in use_targets)
  double reference_rms_px = 0, current_rms_px = 0;  // the two pairs' reconstruction residuals
  double homography_rms_px = 0;                     // H's residual in the four images
  double detector_sigma_px = 0;                     // the a-posteriori sigma behind the goal
  double worst_sigma_px = 0;                        // the largest goal point sigma
};

// Throws projective::Refusal with the reason when no trustworthy goal can be computed.
Goal compute_goal(const StereoObservation& reference, const StereoObservation& current,
                  const GoalOptions& options = {});

}  // namespace vigor::goal_transfer
