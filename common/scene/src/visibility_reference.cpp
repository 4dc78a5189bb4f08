// Brute-force visibility references, independent of the BSP tree.

#include <cmath>

#include "visibility_common.hpp"

namespace vigor::scene {
namespace {

// Does the open segment eye -> x cross the face (any of its convex parts)?
bool crosses_face(const Model& model, const Face& face, const Eigen::Vector3d& eye, const Eigen::Vector3d& x) {
  const Eigen::Vector3d n = face.plane.head<3>();
  const Eigen::Vector3d d = x - eye;
  const double denominator = n.dot(d);
  if (std::abs(denominator) < 1e-15) return false;
  const double t = -(n.dot(eye) + face.plane[3]) / denominator;
  if (t <= 1e-9 || t >= 1 - 1e-9) return false;
  const Eigen::Vector3d y = eye + t * d;
  for (const auto& part : face.convex_parts) {
    bool inside = true;
    for (size_t i = 0; i < part.size() && inside; ++i) {
      const Eigen::Vector3d& p = model.vertices[part[i]];
      const Eigen::Vector3d& q = model.vertices[part[(i + 1) % part.size()]];
      inside = (q - p).cross(y - p).dot(n) > 0;
    }
    if (inside) return true;
  }
  return false;
}

}  // namespace

bool segment_crosses_model(const Model& model, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  for (const auto& face : model.faces) {
    if (crosses_face(model, face, a, b)) return true;
  }
  return false;
}

std::vector<VisibleSegment> visible_segments_raycast(const Model& model, const Eigen::Isometry3d& camera_from_object,
                                                     double step, double near_plane) {
  const Eigen::Vector3d eye = camera_from_object.inverse().translation();
  std::vector<VisibleSegment> segments;
  for (size_t e = 0; e < model.edges.size(); ++e) {
    const Edge& edge = model.edges[e];
    if (!edge.trackable) continue;
    const Eigen::Vector3d a = model.vertices[edge.a], b = model.vertices[edge.b];
    detail::Interval range;
    if (!detail::near_interval(camera_from_object * a, camera_from_object * b, near_plane, range)) continue;
    const double length = (b - a).norm() * (range.hi - range.lo);
    const int samples = std::max(16, static_cast<int>(std::ceil(length / step)));
    auto at = [&](double u) { return a + (range.lo + u * (range.hi - range.lo)) * (b - a); };
    double run_start = -1;
    for (int i = 0; i <= samples; ++i) {
      bool visible = false;
      if (i < samples) {
        const Eigen::Vector3d x = at((i + 0.5) / samples);
        visible = true;
        for (size_t f = 0; f < model.faces.size() && visible; ++f) {
          if (static_cast<int>(f) == edge.left_face || static_cast<int>(f) == edge.right_face) continue;
          visible = !crosses_face(model, model.faces[f], eye, x);
        }
      }
      const double u = static_cast<double>(i) / samples;
      if (visible && run_start < 0) run_start = u;
      if (!visible && run_start >= 0) {
        segments.push_back({static_cast<int>(e), at(run_start), at(u)});
        run_start = -1;
      }
    }
  }
  return segments;
}

std::vector<VisibleSegment> visible_segments_backface_only(const Model& model, const Eigen::Isometry3d& camera_from_object,
                                                           double near_plane) {
  const Eigen::Vector3d eye = camera_from_object.inverse().translation();
  auto faces_eye = [&](int face) {
    if (face < 0) return false;
    const Eigen::Vector4d& p = model.faces[face].plane;
    return p.head<3>().dot(eye) + p[3] > 0;
  };
  std::vector<VisibleSegment> segments;
  for (size_t e = 0; e < model.edges.size(); ++e) {
    const Edge& edge = model.edges[e];
    if (!edge.trackable || !(faces_eye(edge.left_face) || faces_eye(edge.right_face))) continue;
    const Eigen::Vector3d a = model.vertices[edge.a], b = model.vertices[edge.b];
    detail::Interval range;
    if (!detail::near_interval(camera_from_object * a, camera_from_object * b, near_plane, range)) continue;
    segments.push_back({static_cast<int>(e), a + range.lo * (b - a), a + range.hi * (b - a)});
  }
  return segments;
}

}  // namespace vigor::scene
