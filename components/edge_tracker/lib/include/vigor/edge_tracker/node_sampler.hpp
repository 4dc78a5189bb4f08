#pragma once
// Step (b) of the paper's Fig. 3: nodes at regular intervals in image coordinates along the visible
// edges, each with its 3-D point, pixel and image normal (distortion included).

#include <Eigen/Geometry>
#include <vector>
#include <vigor/edge_tracker/model_segment.hpp>
#include <vigor/edge_tracker/tracking_node.hpp>
#include <vigor/geometry/camera_model.hpp>

namespace vigor::edge_tracker {

// The spacing follows the object's size in the image: `spacing_px` while the visible edges give
// between min_nodes and max_nodes nodes at that spacing; a small (far) object gets a finer
// spacing, down to min_spacing_px, so that every visible edge still carries nodes (a 60 px cube
// at 10 px had 27 nodes, too few to tell a good pose from a bad one); a large (near) one a
// coarser spacing so that the frame stays within its time budget (the search costs per node).
struct NodeSamplerConfig {
  double spacing_px = 10.0;     // preferred image distance between nodes along an edge
  double min_spacing_px = 3.0;  // finer nodes than ~2 search smoothing sigmas are not independent
  int min_nodes = 150;          // fewer at spacing_px: the spacing shrinks (0: never)
  int max_nodes = 800;          // more at spacing_px: the spacing grows (0: never)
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
  // The same into `out` (cleared first; its capacity is reused). Returns the spacing used (px).
  double sample_into(const std::vector<ModelSegment>& segments,
                     const Eigen::Isometry3d& camera_from_object,
                     const geometry::CameraModel& camera, std::vector<TrackingNode>& out) const;
  // The spacing for visible edges `projected_length_px` long in all (px).
  double spacing_for(double projected_length_px) const;

  const NodeSamplerConfig& config() const { return config_; }

 private:
  // A segment clipped to the near plane, in both frames, with its projected length (px; 0 when
  // it is behind the camera or cannot be projected).
  struct ClippedSegment {
    int edge = -1;
    Eigen::Vector3d a_obj, b_obj, a, b;
    double length_px = 0;
  };
  ClippedSegment clip_and_measure(const ModelSegment& segment,
                                  const Eigen::Isometry3d& camera_from_object,
                                  const geometry::CameraModel& camera) const;
  void sample_segment(const ClippedSegment& segment, double spacing_px,
                      const geometry::CameraModel& camera, std::vector<TrackingNode>& out) const;
  void drop_unresolvable_pairs(std::vector<TrackingNode>& nodes, double spacing_px) const;

  NodeSamplerConfig config_;
};

}  // namespace vigor::edge_tracker
