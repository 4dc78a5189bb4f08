#include "vigor/goal_transfer/reachability.hpp"

#include <cstdio>

#include "vigor/stereo/patch_pose.hpp"

namespace vigor::goal_transfer {

Reachability check_reachability(const std::array<PixelsById, 2>& goal_pixels,
                                const std::array<stereo::CameraView, 2>& views,
                                const stereo::PatchLayout& layout, const kinematics::ArmModel& arm,
                                const kinematics::JointVector& current,
                                const ReachabilityOptions& options) {
  Reachability r;
  std::vector<std::size_t> indices;
  std::vector<Eigen::Vector3d> points;
  for (std::size_t k = 0; k < layout.size(); ++k) {
    const std::uint32_t id = stereo::PatchLayout::id_of(k);
    const auto l = goal_pixels[0].find(id), rr = goal_pixels[1].find(id);
    if (l == goal_pixels[0].end() || rr == goal_pixels[1].end()) continue;
    const auto t = stereo::triangulate({views[0], views[1]}, {l->second, rr->second});
    if (!t) continue;
    indices.push_back(k);
    points.push_back(t->point_in_base);
  }
  const auto fit = stereo::fit_layout_to_points(layout, indices, points);
  if (!fit) {
    r.reason = "fewer than 3 goal patches could be located with the rig calibration";
    return r;
  }
  r.base_from_flange = fit->base_from_flange;
  if (fit->rms_m > options.max_fit_rms_m) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "the goal patches do not fit the effector's layout (%.1f mm rms): the goal "
                  "would deform the effector",
                  fit->rms_m * 1e3);
    r.reason = buf;
    return r;
  }
  r.joints = arm.inverse_kinematics(fit->base_from_flange, current);
  if (!r.joints) {
    r.reason = "no joint solution reaches the goal pose from the current joints";
    return r;
  }
  const auto& lim = arm.limits();
  for (int i = 0; i < 6; ++i) {
    const double q = (*r.joints)(i);
    if (q < lim.lower(i) + options.joint_margin_rad ||
        q > lim.upper(i) - options.joint_margin_rad) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "joint %d would be at %.1f deg, within %.1f deg of its limit [%.1f, %.1f]",
                    i + 1, q * 180 / M_PI, options.joint_margin_rad * 180 / M_PI,
                    lim.lower(i) * 180 / M_PI, lim.upper(i) * 180 / M_PI);
      r.reason = buf;
      return r;
    }
  }
  r.reachable = true;
  return r;
}

}  // namespace vigor::goal_transfer
