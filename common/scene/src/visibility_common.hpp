#pragma once
// Pieces shared by the visibility methods.

#include <Eigen/Core>
#include <vector>

#include <vigor/scene/bsp.hpp>

namespace vigor::scene::detail {

struct Interval {
  double lo, hi;
};

// Parameter interval [lo, hi] of a + s (b - a), s in [0, 1], with camera z >= near; false if empty.
bool near_interval(const Eigen::Vector3d& a_camera, const Eigen::Vector3d& b_camera, double near, Interval& out);

// intervals minus cut (both sorted, disjoint).
void subtract(std::vector<Interval>& intervals, const Interval& cut);

// The face that decides an edge's visibility: of its two faces the one least edge-on to the eye.
int owner_face(const Model& model, const Edge& edge, const Eigen::Vector3d& eye);

// Sorts by edge and position along it, joins segments that touch, drops short ones.
std::vector<VisibleSegment> merge_segments(const Model& model, std::vector<VisibleSegment> segments, double min_length);

std::vector<VisibleSegment> visible_exact(const BspTree& tree, const Eigen::Isometry3d& camera_from_object,
                                          const VisibilityOptions& options);
std::vector<VisibleSegment> visible_layer_map(const BspTree& tree, const Eigen::Isometry3d& camera_from_object,
                                              const geometry::CameraModel& camera, const VisibilityOptions& options);

}  // namespace vigor::scene::detail
