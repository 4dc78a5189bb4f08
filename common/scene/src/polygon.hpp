#pragma once
// Small planar-polygon helpers shared by the model builder, the BSP and the renderer.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace vigor::scene::detail {

using Points = std::vector<Eigen::Vector3d>;

// Newell's normal: its length is twice the polygon's area, its direction the CCW normal.
Eigen::Vector3d newell_normal(const Points& points);

// Largest distance of a point from the plane through the centroid with unit normal n.
double planarity_error(const Points& points, const Eigen::Vector3d& n);

// True if every turn is to the left (or straight) seen along +n.
bool is_convex(const Points& points, const Eigen::Vector3d& n);

// Ear clipping of a simple polygon (CCW about n) into triangles of indices into points.
// Returns false if the polygon is not simple (no ear found).
bool ear_clip(const Points& points, const Eigen::Vector3d& n, std::vector<std::array<int, 3>>& triangles);

// Classification of a point against plane (n, d): +1 front, -1 back, 0 within eps.
inline int side_of(const Eigen::Vector4d& plane, const Eigen::Vector3d& p, double eps) {
  const double s = plane.head<3>().dot(p) + plane[3];
  return s > eps ? 1 : (s < -eps ? -1 : 0);
}

// Splits a convex polygon by a plane. `labels[i]` tags side i (points[i] -> points[i+1]); the
// pieces keep the labels of the sides they came from and label the cut side `cut_label`.
// A piece is empty if the polygon lies wholly on the other side.
struct LabelledPolygon {
  Points points;
  std::vector<int> labels;
};
void split_convex(const LabelledPolygon& polygon, const Eigen::Vector4d& plane, double eps, int cut_label,
                  LabelledPolygon& front, LabelledPolygon& back);

// Clips a convex 2-D polygon to the rectangle [x0, x1] x [y0, y1] (Sutherland-Hodgman).
void clip_to_rectangle(std::vector<Eigen::Vector2d>& polygon, double x0, double y0, double x1, double y1);

// Clips a convex 2-D polygon to a convex 2-D polygon `window` of either orientation
// (Sutherland-Hodgman); empty if they do not overlap.
void clip_to_convex(std::vector<Eigen::Vector2d>& polygon,
                    const std::vector<Eigen::Vector2d>& window);

}  // namespace vigor::scene::detail
