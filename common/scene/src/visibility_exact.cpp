// Exact hidden-line removal from the BSP order: each trackable edge, taken on the fragments of the
// face that decides its visibility, is clipped against the viewing pyramids of all fragments that
// come before that fragment in the front-to-back order. BSP order guarantees that anything hiding
// part of a fragment comes earlier, so only earlier fragments need testing, and an earlier
// fragment whose pyramid contains an edge point is in front of it.

#include <algorithm>
#include <cmath>

#include "visibility_common.hpp"

namespace vigor::scene::detail {

bool near_interval(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double near, Interval& out) {
  out = {0, 1};
  const double za = a.z() - near, zb = b.z() - near;
  if (za < 0 && zb < 0) return false;
  if (za < 0) out.lo = za / (za - zb);
  if (zb < 0) out.hi = za / (za - zb);
  return out.hi > out.lo;
}

void subtract(std::vector<Interval>& intervals, const Interval& cut) {
  if (cut.hi <= cut.lo) return;
  std::vector<Interval> result;
  result.reserve(intervals.size() + 1);
  for (const auto& i : intervals) {
    if (cut.hi <= i.lo || cut.lo >= i.hi) {
      result.push_back(i);
      continue;
    }
    if (cut.lo > i.lo) result.push_back({i.lo, cut.lo});
    if (cut.hi < i.hi) result.push_back({cut.hi, i.hi});
  }
  intervals = std::move(result);
}

int owner_face(const Model& model, const Edge& edge, const Eigen::Vector3d& eye) {
  if (edge.right_face < 0) return edge.left_face;
  auto facing = [&](int face) {
    const Eigen::Vector4d& p = model.faces[face].plane;
    const Eigen::Vector3d mid = 0.5 * (model.vertices[edge.a] + model.vertices[edge.b]);
    return std::abs(p.head<3>().dot(eye) + p[3]) / (eye - mid).norm();
  };
  return facing(edge.left_face) >= facing(edge.right_face) ? edge.left_face : edge.right_face;
}

std::vector<VisibleSegment> merge_segments(const Model& model, std::vector<VisibleSegment> segments, double min_length) {
  auto position = [&](const VisibleSegment& s) {
    const Edge& e = model.edges[s.edge];
    return (s.start - model.vertices[e.a]).dot(model.vertices[e.b] - model.vertices[e.a]);
  };
  std::sort(segments.begin(), segments.end(), [&](const VisibleSegment& x, const VisibleSegment& y) {
    return x.edge != y.edge ? x.edge < y.edge : position(x) < position(y);
  });
  std::vector<VisibleSegment> merged;
  for (const auto& s : segments) {
    if (!merged.empty() && merged.back().edge == s.edge && (merged.back().end - s.start).norm() < 1e-9) {
      merged.back().end = s.end;
    } else {
      merged.push_back(s);
    }
  }
  std::erase_if(merged, [&](const VisibleSegment& s) { return (s.end - s.start).norm() <= min_length; });
  return merged;
}

namespace {

// The pyramid from the eye through a convex polygon, as planes through the origin (camera frame):
// X is inside when every n_i . X > 0.
struct Pyramid {
  int face = -1;
  std::vector<Eigen::Vector3d> normals;
  bool valid = false;
};

Pyramid make_pyramid(const Fragment& fragment, const Eigen::Isometry3d& camera_from_object, double near) {
  Pyramid pyramid;
  pyramid.face = fragment.face;
  // Near-plane clip (a polygon crossing z = 0 has no meaningful pyramid).
  std::vector<Eigen::Vector3d> points;
  const size_t count = fragment.points.size();
  std::vector<Eigen::Vector3d> camera(count);
  for (size_t i = 0; i < count; ++i) camera[i] = camera_from_object * fragment.points[i];
  for (size_t i = 0; i < count; ++i) {
    const auto& p = camera[i];
    const auto& q = camera[(i + 1) % count];
    if (p.z() >= near) points.push_back(p);
    if ((p.z() >= near) != (q.z() >= near)) points.push_back(p + (near - p.z()) / (q.z() - p.z()) * (q - p));
  }
  if (points.size() < 3) return pyramid;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  double orientation = 0;
  for (size_t i = 0; i < points.size(); ++i) orientation += points[i].cross(points[(i + 1) % points.size()]).dot(centroid);
  if (std::abs(orientation) < 1e-18) return pyramid;  // seen edge-on: hides nothing
  const double sign = orientation > 0 ? 1.0 : -1.0;
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector3d n = sign * points[i].cross(points[(i + 1) % points.size()]);
    const double norm = n.norm();
    if (norm < 1e-15) continue;  // repeated point
    pyramid.normals.push_back(n / norm);
  }
  pyramid.valid = pyramid.normals.size() >= 3;
  return pyramid;
}

// The part of a + s (b - a), s in [lo, hi], strictly inside the pyramid (shrunk by a hair so that
// an occluder merely touching the edge does not hide it).
bool inside_interval(const Pyramid& pyramid, const Eigen::Vector3d& a, const Eigen::Vector3d& b, Interval& out) {
  constexpr double kAngularMargin = 1e-9;
  const Eigen::Vector3d d = b - a;
  const double scale = std::max(a.norm(), b.norm());
  double lo = out.lo, hi = out.hi;
  for (const auto& n : pyramid.normals) {
    const double alpha = n.dot(a) - kAngularMargin * scale, beta = n.dot(d);
    // alpha + s beta > 0
    if (std::abs(beta) < 1e-300) {
      if (alpha <= 0) return false;
      continue;
    }
    const double s = -alpha / beta;
    if (beta > 0) {
      lo = std::max(lo, s);
    } else {
      hi = std::min(hi, s);
    }
    if (hi <= lo) return false;
  }
  out = {lo, hi};
  return true;
}

}  // namespace

std::vector<VisibleSegment> visible_exact(const BspTree& tree, const Eigen::Isometry3d& camera_from_object,
                                          const VisibilityOptions& options) {
  const Model& model = tree.model();
  const Eigen::Vector3d eye = camera_from_object.inverse().translation();
  const std::vector<int> order = tree.front_to_back(eye);
  const auto& fragments = tree.fragments();

  std::vector<int> owner(model.edges.size(), -1);
  for (size_t e = 0; e < model.edges.size(); ++e)
    if (model.edges[e].trackable) owner[e] = owner_face(model, model.edges[e], eye);

  std::vector<Pyramid> pyramids;
  pyramids.reserve(order.size());
  std::vector<VisibleSegment> segments;
  for (int index : order) {
    const Fragment& fragment = fragments[index];
    const size_t count = fragment.points.size();
    for (size_t i = 0; i < count; ++i) {
      const int e = fragment.side_edges[i];
      if (e < 0 || owner[e] != fragment.face) continue;
      const Edge& edge = model.edges[e];
      const Eigen::Vector3d& a_object = fragment.points[i];
      const Eigen::Vector3d& b_object = fragment.points[(i + 1) % count];
      const Eigen::Vector3d a = camera_from_object * a_object, b = camera_from_object * b_object;
      Interval visible_range;
      if (!near_interval(a, b, options.near_plane, visible_range)) continue;
      std::vector<Interval> visible{visible_range};
      for (const Pyramid& p : pyramids) {
        if (!p.valid || p.face == edge.left_face || p.face == edge.right_face) continue;
        Interval hidden = visible_range;
        if (inside_interval(p, a, b, hidden)) subtract(visible, hidden);
        if (visible.empty()) break;
      }
      // Fragment sides run along their face's loop: against the edge's a->b on its right face.
      const bool reversed = fragment.face != edge.left_face;
      for (const auto& v : visible) {
        VisibleSegment s{e, a_object + v.lo * (b_object - a_object), a_object + v.hi * (b_object - a_object)};
        if (reversed) std::swap(s.start, s.end);
        segments.push_back(s);
      }
    }
    pyramids.push_back(make_pyramid(fragment, camera_from_object, options.near_plane));
  }
  return merge_segments(model, std::move(segments), options.min_segment_length);
}

}  // namespace vigor::scene::detail

namespace vigor::scene {

std::vector<VisibleSegment> BspTree::visible_segments(const Eigen::Isometry3d& camera_from_object,
                                                      const geometry::CameraModel& camera,
                                                      const VisibilityOptions& options) const {
  if (options.method == VisibilityMethod::kLayerMap) return detail::visible_layer_map(*this, camera_from_object, camera, options);
  return detail::visible_exact(*this, camera_from_object, options);
}

double total_length(const std::vector<VisibleSegment>& segments) {
  double sum = 0;
  for (const auto& s : segments) sum += (s.end - s.start).norm();
  return sum;
}

std::vector<double> length_per_edge(const Model& model, const std::vector<VisibleSegment>& segments) {
  std::vector<double> lengths(model.edges.size(), 0.0);
  for (const auto& s : segments) lengths.at(s.edge) += (s.end - s.start).norm();
  return lengths;
}

}  // namespace vigor::scene
