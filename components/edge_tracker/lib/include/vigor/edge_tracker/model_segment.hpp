#pragma once
// What the tracker needs from hidden-line removal: the visible pieces of the trackable model edges
// at a pose (paper §2.3.2). An interface so that the tracking step can be tested with hand-made
// segments and run with the BSP (bsp_visibility.hpp) in production.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include <vigor/geometry/camera_model.hpp>

namespace vigor::edge_tracker {

// A visible piece of model edge `edge`, object frame. Its direction (start -> end) must be the
// same every frame for a given edge: it fixes the sign of the node normals, hence the polarity.
struct ModelSegment {
  int edge = -1;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
};

class VisibilitySource {
 public:
  virtual ~VisibilitySource() = default;
  virtual std::vector<ModelSegment> visible_segments(const Eigen::Isometry3d& camera_from_object,
                                                     const geometry::CameraModel& camera) const = 0;
};

// Always the same segments (tests, or a model with no self-occlusion).
class FixedSegments final : public VisibilitySource {
 public:
  explicit FixedSegments(std::vector<ModelSegment> segments) : segments_(std::move(segments)) {}
  std::vector<ModelSegment> visible_segments(const Eigen::Isometry3d&,
                                             const geometry::CameraModel&) const override {
    return segments_;
  }

 private:
  std::vector<ModelSegment> segments_;
};

}  // namespace vigor::edge_tracker
