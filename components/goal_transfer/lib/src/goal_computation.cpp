#include "vigor/goal_transfer/goal_computation.hpp"

#include <algorithm>
#include <optional>
#include <string>

#include "vigor/projective/joint_goal.hpp"
#include "vigor/projective/refusal.hpp"

namespace vigor::goal_transfer {
namespace {

using projective::Refusal;

struct PairReconstruction {
  projective::TwoViewReconstruction two_view;
  std::map<std::uint32_t, std::size_t> target_index;  // target id -> match index (inliers only)
};

// The pair's matches: every target and every patch seen in both images (the patches help fix F
// when the workpiece offers few targets; they are other scene points of the same exposure).
PairReconstruction reconstruct(const StereoObservation& o, const projective::TwoViewOptions& opt,
                               const char* which) {
  std::vector<Eigen::Vector2d> left, right;
  std::vector<std::uint32_t> target_ids;
  for (const auto& [id, px] : o.targets[0]) {
    const auto it = o.targets[1].find(id);
    if (it == o.targets[1].end()) continue;
    left.push_back(px);
    right.push_back(it->second);
    target_ids.push_back(id);
  }
  for (const auto& [id, px] : o.effector[0]) {
    const auto it = o.effector[1].find(id);
    if (it == o.effector[1].end()) continue;
    left.push_back(px);
    right.push_back(it->second);
  }
  PairReconstruction r;
  try {
    r.two_view = projective::reconstruct_two_view(left, right, opt);
  } catch (const Refusal& e) {
    throw Refusal(std::string(which) + " pair: " + e.what());
  }
  for (std::size_t i = 0; i < target_ids.size(); ++i) {
    if (r.two_view.inlier[i]) r.target_index[target_ids[i]] = i;
  }
  return r;
}

}  // namespace

Goal compute_goal(const StereoObservation& reference, const StereoObservation& current,
                  const GoalOptions& options) {
  for (int c = 0; c < 2; ++c) {
    if (reference.effector[static_cast<std::size_t>(c)].empty()) {
      throw Refusal("the reference pair shows no control patch: nothing to transfer");
    }
  }
  const PairReconstruction ref = reconstruct(reference, options.two_view, "reference");
  const PairReconstruction cur = reconstruct(current, options.two_view, "current");

  projective::ObservedReconstruction s1, s2;
  s1.left = ref.two_view.left;
  s1.right = ref.two_view.right;
  s2.left = cur.two_view.left;
  s2.right = cur.two_view.right;
  std::vector<std::uint32_t> ids;
  for (const auto& [id, i] : ref.target_index) {
    if (!options.use_targets.empty() && !options.use_targets.count(id)) continue;
    const auto j = cur.target_index.find(id);
    if (j == cur.target_index.end()) continue;
    ids.push_back(id);
    s1.points.push_back(ref.two_view.points[i]);
    s1.x_left.push_back(reference.targets[0].at(id));
    s1.x_right.push_back(reference.targets[1].at(id));
    s2.points.push_back(cur.two_view.points[j->second]);
    s2.x_left.push_back(current.targets[0].at(id));
    s2.x_right.push_back(current.targets[1].at(id));
  }
  Goal goal;
  goal.targets_offered = ids.size();
  const projective::SpaceHomography H =
      projective::estimate_space_homography(s1, s2, options.homography);
  goal.H = H.H;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (H.inlier[k]) goal.targets_used.push_back(ids[k]);
  }
  goal.reference_rms_px = ref.two_view.rms_px;
  goal.current_rms_px = cur.two_view.rms_px;
  goal.homography_rms_px = H.rms_px;

  // Everything refined at once (joint_goal.hpp): the goal points and their sigma reflect both
  // epipolar geometries, H and the taught patches together.
  projective::JointInput joint;
  joint.reference = {ref.two_view.left, ref.two_view.right};
  joint.current = {cur.two_view.left, cur.two_view.right};
  joint.H = H.H;
  joint.floor_sigma_px = options.two_view.floor_sigma_px;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (!H.inlier[k]) continue;
    joint.targets.push_back(
        {H.reference_points[k], s1.x_left[k], s1.x_right[k], s2.x_left[k], s2.x_right[k]});
  }
  auto seen_by_both = [](const StereoObservation& o, const projective::TwoViewReconstruction& tv,
                         std::uint32_t id,
                         const Eigen::Vector2d& left_px) -> std::optional<projective::JointPoint> {
    const auto right = o.effector[1].find(id);
    if (right == o.effector[1].end()) return std::nullopt;
    const auto t = projective::triangulate_optimal(tv.left, tv.right, left_px, right->second, 1.0);
    return projective::JointPoint{t.point, left_px, right->second};
  };
  for (const auto& [id, px] : reference.effector[0]) {
    if (auto p = seen_by_both(reference, ref.two_view, id, px)) joint.taught[id] = *p;
  }
  for (const auto& [id, px] : current.effector[0]) {
    if (auto p = seen_by_both(current, cur.two_view, id, px)) joint.current_effector.push_back(*p);
  }
  if (joint.taught.empty()) {
    throw Refusal("no control patch was seen in both reference images: nothing to transfer");
  }
  const projective::JointGoal refined = projective::refine_goal_jointly(joint);
  goal.H = refined.H;
  goal.detector_sigma_px = refined.sigma_px;
  for (std::size_t c = 0; c < 2; ++c) {
    for (const auto& [id, g] : refined.points[c]) {
      goal.points[c][id] = g;
      goal.worst_sigma_px = std::max(goal.worst_sigma_px, g.sigma_px);
    }
  }
  if (goal.points[0].empty() || goal.points[1].empty()) {
    throw Refusal("no control patch was seen in both reference images: nothing to transfer");
  }
  if (goal.worst_sigma_px > options.max_sigma_px) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the goal is too uncertain: a goal point's predicted sigma is %.3f px (limit "
                  "%.3f px; more or better spread workpiece targets help)",
                  goal.worst_sigma_px, options.max_sigma_px);
    throw Refusal(buf);
  }
  return goal;
}

}  // namespace vigor::goal_transfer
