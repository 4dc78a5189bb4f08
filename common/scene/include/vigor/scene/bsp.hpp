#pragma once
// Hidden-line removal with a binary space partition tree (paper §2.3.1-2.3.2, ref. [2]).
//
// Built once per model: each node holds one plane of the model and the convex polygon fragments
// lying in it; fragments straddling a node's plane are split. Per frame an in-order traversal
// from the viewpoint yields the fragments front to back (or back to front, painter's order),
// from which the visible portions of every trackable edge are computed.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include <vigor/geometry/camera_model.hpp>
#include <vigor/scene/model.hpp>

namespace vigor::scene {

// The visible part of a trackable model edge, object frame; start and end run the same way as
// the edge (from Edge::a towards Edge::b). One edge may give several segments.
struct VisibleSegment {
  int edge = -1;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
};

// A convex piece of a face after BSP splitting.
struct Fragment {
  int face = -1;
  std::vector<Eigen::Vector3d> points;  // object frame, CCW seen from outside
  // For each side i (points[i] -> points[i+1]): the model edge it lies on, or -1 if the side is
  // interior to the face (a convex-part diagonal or a BSP cut).
  std::vector<int> side_edges;
};

// Measured (bench_scene, ship part, 2-core VM, CPU time per view): exact clipping 33 us, layer map
// 0.77 ms; against ray casting over 200 random views the exact method's visible length agrees to
// 0.02 % (worst), the layer map's to 0.2 % (median) but loses faces thinner than a pixel (worst
// 9 %). Exact clipping is the default.
enum class VisibilityMethod {
  kExactClipping,  // analytic: each edge clipped against the viewing pyramids of nearer fragments
  kLayerMap,       // the paper's: face ids painted into an id buffer, sampled along the edges
};

struct VisibilityOptions {
  VisibilityMethod method = VisibilityMethod::kExactClipping;
  double near_plane = 1e-3;      // camera z below which edges are clipped away (metres)
  double layer_map_step = 1.0;   // layer map: sample spacing along edges (pixels)
  double min_segment_length = 0; // segments shorter than this are dropped (metres)
};

class BspTree {
 public:
  struct Node {
    Eigen::Vector4d plane = Eigen::Vector4d::Zero();
    std::vector<int> fragments;  // indices into fragments()
    int front = -1;              // child on the side the plane's normal points to
    int back = -1;
  };

  // Keeps a reference to `model`, which must outlive the tree.
  explicit BspTree(const Model& model);

  const Model& model() const { return *model_; }
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Fragment>& fragments() const { return fragments_; }
  int root() const { return root_; }
  // How many input polygons were cut by a partitioning plane while building.
  int split_count() const { return split_count_; }
  int depth() const;

  // In-order traversal from the eye (object frame): fragment indices nearest first.
  std::vector<int> front_to_back(const Eigen::Vector3d& eye_in_object) const;
  std::vector<int> back_to_front(const Eigen::Vector3d& eye_in_object) const;

  // The visible portions of every trackable edge, clipped at the near plane (not at the image
  // border: check nodes with CameraModel::in_image). The lens distortion does not change what is
  // visible; the camera is used by the layer map (image size and K) only.
  std::vector<VisibleSegment> visible_segments(const Eigen::Isometry3d& camera_from_object,
                                               const geometry::CameraModel& camera,
                                               const VisibilityOptions& options = {}) const;

 private:
  const Model* model_;
  std::vector<Node> nodes_;
  std::vector<Fragment> fragments_;
  int root_ = -1;
  int split_count_ = 0;
};

// Brute-force references, independent of the tree. Ray casting: each trackable edge is sampled
// every `step` metres; a sample is visible when the segment from the eye to it crosses no face
// (other than the edge's own); runs of visible samples become segments.
std::vector<VisibleSegment> visible_segments_raycast(const Model& model,
                                                     const Eigen::Isometry3d& camera_from_object,
                                                     double step = 1e-4, double near_plane = 1e-3);
// True if the open segment a -> b crosses a face of the model (b hidden from an eye at a, or a
// from b); the ray-casting references' test, for truth checks such as a target's visibility.
bool segment_crosses_model(const Model& model, const Eigen::Vector3d& a, const Eigen::Vector3d& b);
// Back-face culling alone: a trackable edge is visible, whole, if one of its faces faces the eye
// (a boundary edge if its face does). Wrong under self-occlusion; kept as the naive baseline.
std::vector<VisibleSegment> visible_segments_backface_only(const Model& model,
                                                           const Eigen::Isometry3d& camera_from_object,
                                                           double near_plane = 1e-3);

// Sum of the lengths of the segments (metres).
double total_length(const std::vector<VisibleSegment>& segments);
// Per edge visible length (metres), indexed by edge.
std::vector<double> length_per_edge(const Model& model, const std::vector<VisibleSegment>& segments);

}  // namespace vigor::scene
