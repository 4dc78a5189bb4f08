#include "polygon.hpp"

#include <cmath>
#include <tuple>

namespace vigor::scene::detail {

Eigen::Vector3d newell_normal(const Points& points) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  const size_t count = points.size();
  for (size_t i = 0; i < count; ++i) n += points[i].cross(points[(i + 1) % count]);
  return n;
}

double planarity_error(const Points& points, const Eigen::Vector3d& n) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  double worst = 0;
  for (const auto& p : points) worst = std::max(worst, std::abs(n.dot(p - centroid)));
  return worst;
}

bool is_convex(const Points& points, const Eigen::Vector3d& n) {
  const size_t count = points.size();
  double scale = 0;
  for (size_t i = 0; i < count; ++i) scale = std::max(scale, (points[(i + 1) % count] - points[i]).norm());
  const double eps = 1e-12 * scale * scale;
  for (size_t i = 0; i < count; ++i) {
    const auto& a = points[i];
    const auto& b = points[(i + 1) % count];
    const auto& c = points[(i + 2) % count];
    if ((b - a).cross(c - b).dot(n) < -eps) return false;
  }
  return true;
}

namespace {

// Twice the signed area of triangle (a, b, c) about n.
double turn(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
            const Eigen::Vector3d& n) {
  return (b - a).cross(c - a).dot(n);
}

bool inside_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                     const Eigen::Vector3d& c, const Eigen::Vector3d& n) {
  return turn(a, b, p, n) >= 0 && turn(b, c, p, n) >= 0 && turn(c, a, p, n) >= 0;
}

}  // namespace

bool ear_clip(const Points& points, const Eigen::Vector3d& n, std::vector<std::array<int, 3>>& triangles) {
  std::vector<int> ring(points.size());
  for (size_t i = 0; i < ring.size(); ++i) ring[i] = static_cast<int>(i);
  triangles.clear();
  while (ring.size() > 3) {
    bool clipped = false;
    const size_t count = ring.size();
    for (size_t i = 0; i < count && !clipped; ++i) {
      const int ia = ring[(i + count - 1) % count], ib = ring[i], ic = ring[(i + 1) % count];
      const auto &a = points[ia], &b = points[ib], &c = points[ic];
      if (turn(a, b, c, n) <= 0) continue;  // reflex or straight: not an ear
      bool empty = true;
      for (int j : ring) {
        if (j == ia || j == ib || j == ic) continue;
        if (points[j] == a || points[j] == b || points[j] == c) continue;
        if (inside_triangle(points[j], a, b, c, n)) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      triangles.push_back({ia, ib, ic});
      ring.erase(ring.begin() + static_cast<long>(i));
      clipped = true;
    }
    if (!clipped) return false;
  }
  if (turn(points[ring[0]], points[ring[1]], points[ring[2]], n) > 0) triangles.push_back({ring[0], ring[1], ring[2]});
  return true;
}

void split_convex(const LabelledPolygon& polygon, const Eigen::Vector4d& plane, double eps, int cut_label,
                  LabelledPolygon& front, LabelledPolygon& back) {
  front = {};
  back = {};
  const size_t count = polygon.points.size();
  std::vector<double> distance(count);
  std::vector<int> side(count);
  for (size_t i = 0; i < count; ++i) {
    distance[i] = plane.head<3>().dot(polygon.points[i]) + plane[3];
    side[i] = distance[i] > eps ? 1 : (distance[i] < -eps ? -1 : 0);
  }
  // Walk the sides; a vertex on the plane goes to both pieces. The side leaving a piece's last
  // vertex keeps the original label unless the piece continues along the cut.
  auto push = [](LabelledPolygon& piece, const Eigen::Vector3d& p, int label) {
    piece.points.push_back(p);
    piece.labels.push_back(label);
  };
  for (size_t i = 0; i < count; ++i) {
    const size_t j = (i + 1) % count;
    const auto& p = polygon.points[i];
    const int label = polygon.labels[i];
    if (side[i] >= 0) push(front, p, (side[j] >= 0) ? label : (side[i] == 0 ? cut_label : label));
    if (side[i] <= 0) push(back, p, (side[j] <= 0) ? label : (side[i] == 0 ? cut_label : label));
    if (side[i] * side[j] < 0) {
      const double t = distance[i] / (distance[i] - distance[j]);
      const Eigen::Vector3d q = p + t * (polygon.points[j] - p);
      // q starts the rest of side i on the far side; the piece we leave continues along the cut.
      if (side[i] > 0) {
        push(front, q, cut_label);
        push(back, q, label);
      } else {
        push(back, q, cut_label);
        push(front, q, label);
      }
    }
  }
  // A vertex on the plane followed by a vertex on the far side: in the near piece the side from
  // that vertex is the cut (handled above); pieces with < 3 points or all points on the plane vanish.
  auto valid = [&](LabelledPolygon& piece, int wanted) {
    if (piece.points.size() < 3) return false;
    for (size_t i = 0; i < count; ++i)
      if (side[i] == wanted) return true;
    return false;
  };
  if (!valid(front, 1)) front = {};
  if (!valid(back, -1)) back = {};
}

void clip_to_rectangle(std::vector<Eigen::Vector2d>& polygon, double x0, double y0, double x1, double y1) {
  // Each boundary as (axis, limit, keep values above the limit?)
  const std::array<std::tuple<int, double, bool>, 4> boundaries = {
      std::tuple{0, x0, true}, std::tuple{0, x1, false}, std::tuple{1, y0, true}, std::tuple{1, y1, false}};
  for (const auto& [axis, limit, above] : boundaries) {
    std::vector<Eigen::Vector2d> out;
    const size_t count = polygon.size();
    auto inside = [&](const Eigen::Vector2d& p) { return above ? p[axis] >= limit : p[axis] <= limit; };
    for (size_t i = 0; i < count; ++i) {
      const Eigen::Vector2d& p = polygon[i];
      const Eigen::Vector2d& q = polygon[(i + 1) % count];
      if (inside(p)) out.push_back(p);
      if (inside(p) != inside(q)) out.push_back(p + (limit - p[axis]) / (q[axis] - p[axis]) * (q - p));
    }
    polygon = std::move(out);
  }
}

void clip_to_convex(std::vector<Eigen::Vector2d>& polygon,
                    const std::vector<Eigen::Vector2d>& window) {
  const size_t sides = window.size();
  double area2 = 0;
  for (size_t i = 0; i < sides; ++i) {
    const Eigen::Vector2d& p = window[i];
    const Eigen::Vector2d& q = window[(i + 1) % sides];
    area2 += p.x() * q.y() - q.x() * p.y();
  }
  if (sides < 3 || area2 == 0) {
    polygon.clear();
    return;
  }
  const double orientation = area2 > 0 ? 1 : -1;
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < sides && !polygon.empty(); ++i) {
    const Eigen::Vector2d& a = window[i];
    const Eigen::Vector2d edge = window[(i + 1) % sides] - a;
    // > 0 on the window's inner side of this edge
    auto side = [&](const Eigen::Vector2d& p) {
      return orientation * (edge.x() * (p.y() - a.y()) - edge.y() * (p.x() - a.x()));
    };
    out.clear();
    const size_t count = polygon.size();
    for (size_t k = 0; k < count; ++k) {
      const Eigen::Vector2d& p = polygon[k];
      const Eigen::Vector2d& q = polygon[(k + 1) % count];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) out.push_back(p + sp / (sp - sq) * (q - p));
    }
    polygon.swap(out);
  }
  if (polygon.size() < 3) polygon.clear();
}

}  // namespace vigor::scene::detail
