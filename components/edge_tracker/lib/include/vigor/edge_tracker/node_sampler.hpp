#pragma once
// Step (b) of the paper's Fig. 3: nodes at regular intervals in image coordinates along the visible
// edges, each with its 3-D point, pixel and image normal (distortion included).

#include <Eigen/Geometry>
#include <vector>
#include <vigor/geometry/camera_model.hpp>
#include <vigor/edge_tracker/model_segment.hpp>
#include <vigor/edge_tracker/tracking_node.hpp>

namespace vigor::edge_tracker {

struct NodeSamplerConfig {
  double spacing_px = 10.0;        // image distance between nodes along an edge
  double border_margin_px = 14.0;  // nodes closer to the border are dropped (search must fit)
  double min_segment_px = 4.0;     // projected pieces shorter than this get no node
  double near_plane = 1e-3;        // metres: segments are clipped to camera z >= near_plane
  // Two nearly parallel visible edges closer than this in the image cannot be told apart by the
  // 1-D search: a node on either may lock onto the other's edge, a stable wrong minimum (seen
  // at the cell's square-on view: the stiffener flanges' inner faces, 1.4-2.1 px apart, pulled
  // the pose 8-11 mm off). Such nodes get dropped on both edges; 0 keeps them.
  double min_edge_separation_px = 3.0;
};

class NodeSampler {
 public:
  explicit NodeSampler(NodeSamplerConfig config = {});

  std::vector<TrackingNode> sample(const std::vector<ModelSegment>& segments,
                                   const Eigen::Isometry3d& camera_from_object,
                                   const geometry::CameraModel& camera) const;
  // The same into `out` (cleared first; its capacity is reused).
  void sample_into(const std::vector<ModelSegment>& segments,
                   const Eigen::Isometry3d& camera_from_object, const geometry::CameraModel& camera,
                   std::vector<TrackingNode>& out) const;

  const NodeSamplerConfig& config() const { return config_; }

 private:
  void sample_segment(const ModelSegment& segment, const Eigen::Isometry3d& camera_from_object,
                      const geometry::CameraModel& camera, std::vector<TrackingNode>& out) const;
  void drop_unresolvable_pairs(std::vector<TrackingNode>& nodes) const;

  NodeSamplerConfig config_;
};

}  // namespace vigor::edge_tracker
