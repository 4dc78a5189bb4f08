#include "vigor/edge_tracker/bsp_visibility.hpp"

namespace vigor::edge_tracker {

BspVisibility::BspVisibility(scene::Model model, scene::VisibilityOptions options)
    : model_(std::make_unique<const scene::Model>(std::move(model))),
      tree_(std::make_unique<const scene::BspTree>(*model_)),
      options_(options) {}

std::vector<ModelSegment> BspVisibility::visible_segments(
    const Eigen::Isometry3d& camera_from_object, const geometry::CameraModel& camera) const {
  std::vector<ModelSegment> out;
  for (const scene::VisibleSegment& s : tree_->visible_segments(camera_from_object, camera, options_)) {
    out.push_back({s.edge, s.start, s.end});
  }
  return out;
}

}  // namespace vigor::edge_tracker
