#pragma once
// The production VisibilitySource: hidden-line removal with the scene library's BSP tree
// (paper §2.3.1-2.3.2).

#include <memory>

#include <vigor/scene/bsp.hpp>
#include <vigor/scene/model.hpp>
#include <vigor/edge_tracker/model_segment.hpp>

namespace vigor::edge_tracker {

class BspVisibility final : public VisibilitySource {
 public:
  explicit BspVisibility(scene::Model model, scene::VisibilityOptions options = {});

  std::vector<ModelSegment> visible_segments(const Eigen::Isometry3d& camera_from_object,
                                             const geometry::CameraModel& camera) const override;

  const scene::Model& model() const { return *model_; }
  const scene::BspTree& tree() const { return *tree_; }

 private:
  std::unique_ptr<const scene::Model> model_;  // the tree points into it: keep its address fixed
  std::unique_ptr<const scene::BspTree> tree_;
  scene::VisibilityOptions options_;
};

}  // namespace vigor::edge_tracker
