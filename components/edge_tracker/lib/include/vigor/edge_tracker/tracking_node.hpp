#pragma once
// A tracking node (paper §2.3, Fig. 3b): a point on a visible model edge, where the image is
// searched along the projected edge's normal.

#include <Eigen/Core>

namespace vigor::edge_tracker {

struct TrackingNode {
  int edge = -1;                                          // model edge id
  Eigen::Vector3d point_object = Eigen::Vector3d::Zero();  // object frame
  Eigen::Vector3d direction_object = Eigen::Vector3d::UnitX();  // unit, edge start -> end
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();         // its projection at the sampling pose
  // Unit image normal of the projected edge: the edge tangent (start -> end) turned by +90 deg
  // (n = (-t_y, t_x)). Distances d and polarities are measured along it.
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
};

}  // namespace vigor::edge_tracker
