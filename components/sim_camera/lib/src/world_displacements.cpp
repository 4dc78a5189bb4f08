#include "vigor/sim_camera/world_displacements.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

namespace vigor::sim_camera {

std::string WorldDisplacements::post(const std::string& what, const std::vector<double>& v) {
  bool known = what == "part" || what == "rig";
  for (const auto& c : cameras_) known = known || what == c;
  if (!known) {
    std::string names = "part, rig";
    for (const auto& c : cameras_) names += ", " + c;
    return "text must name the body (" + names + "), got '" + what + "'";
  }
  if (v.size() != 6) return "values must be tx ty tz rx ry rz";
  for (double x : v) {
    if (!std::isfinite(x)) return "values must be finite";
  }
  const Eigen::Vector3d t(v[0], v[1], v[2]), rv(v[3], v[4], v[5]);
  if (t.norm() > 2 || rv.norm() > M_PI) return "a displacement of more than 2 m or pi rad";
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.translation() = t;
  if (rv.norm() > 0) D.linear() = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
  std::lock_guard lock(mutex_);
  pending_.emplace_back(what, D);
  return "";
}

void WorldDisplacements::apply(RigView& view) {
  std::vector<std::pair<std::string, Eigen::Isometry3d>> todo;
  {
    std::lock_guard lock(mutex_);
    todo.swap(pending_);
  }
  for (const auto& [what, D] : todo) {
    if (what == "part") {
      view.set_base_from_part(D * view.base_from_part());
    } else {
      for (std::size_t i = 0; i < view.camera_count(); ++i) {
        if (what == "rig" || view.camera(i).name == what) {
          view.set_base_from_camera(i, D * view.camera(i).base_from_camera);
        }
      }
    }
    spdlog::info("the {} moved by {:.1f} mm and {:.2f} deg (OP_SIM_DISPLACE)", what,
                 D.translation().norm() * 1e3, Eigen::AngleAxisd(D.linear()).angle() * 180 / M_PI);
    ++applied_;
  }
}

}  // namespace vigor::sim_camera
