// From a polygon soup to a Model: repair (model_repair.cpp), T-junction removal, coplanar merging
// (paper §2.3.1: "each node contains the equation of a plane ... together with a list of edges and
// convex polygons in that plane"), distinct planes, and feature edges.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vigor/scene/model.hpp>

#include "model_repair.hpp"
#include "polygon.hpp"

namespace vigor::scene {
namespace {

using detail::Points;
using detail::Polygon;
using detail::UnionFind;
using detail::VertexIndex;

std::uint64_t key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// Inserts into each side of `loop` the vertices lying on it, so that neighbouring faces share
// whole sides (no T-junctions) and edges can be paired by their end points.
void insert_vertices_on_sides(std::vector<int>& loop, const std::vector<Eigen::Vector3d>& v,
                              const VertexIndex& index, double tol) {
  std::vector<int> result;
  for (size_t i = 0; i < loop.size(); ++i) {
    const int a = loop[i], b = loop[(i + 1) % loop.size()];
    result.push_back(a);
    const Eigen::Vector3d ab = v[b] - v[a];
    const double length2 = ab.squaredNorm();
    std::vector<std::pair<double, int>> on_side;
    index.for_each_in_x(std::min(v[a].x(), v[b].x()) - tol, std::max(v[a].x(), v[b].x()) + tol,
                        [&](int c) {
                          if (c == a || c == b) return;
                          const double t = (v[c] - v[a]).dot(ab) / length2;
                          if (t <= 0 || t >= 1) return;
                          if ((v[a] + t * ab - v[c]).norm() <= tol) on_side.emplace_back(t, c);
                        });
    std::sort(on_side.begin(), on_side.end());
    for (const auto& [t, c] : on_side) result.push_back(c);
  }
  loop = std::move(result);
}

bool coplanar(const Polygon& p, const Polygon& q, const std::vector<Eigen::Vector3d>& v,
              const ModelOptions& options, double tolerance) {
  if (p.normal.dot(q.normal) < std::cos(options.coplanar_angle)) return false;
  for (int i : q.loop)
    if (std::abs(p.normal.dot(v[i]) + p.d) > tolerance) return false;
  return true;
}

// Chains boundary half-edges (a -> b) into closed loops.
std::vector<std::vector<int>> chain_loops(const std::vector<std::pair<int, int>>& half_edges) {
  std::unordered_multimap<int, size_t> from;
  for (size_t i = 0; i < half_edges.size(); ++i) from.emplace(half_edges[i].first, i);
  std::vector<bool> used(half_edges.size(), false);
  std::vector<std::vector<int>> loops;
  for (size_t start = 0; start < half_edges.size(); ++start) {
    if (used[start]) continue;
    std::vector<int> loop;
    size_t current = start;
    while (true) {
      used[current] = true;
      loop.push_back(half_edges[current].first);
      const int next_vertex = half_edges[current].second;
      if (next_vertex == half_edges[start].first) break;
      auto [lo, hi] = from.equal_range(next_vertex);
      size_t next = half_edges.size();
      for (auto it = lo; it != hi; ++it)
        if (!used[it->second]) {
          next = it->second;
          break;
        }
      if (next == half_edges.size()) throw std::runtime_error("open boundary loop");
      current = next;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

double signed_area(const std::vector<int>& loop, const std::vector<Eigen::Vector3d>& v,
                   const Eigen::Vector3d& n) {
  Points points;
  for (int i : loop) points.push_back(v[i]);
  return 0.5 * detail::newell_normal(points).dot(n);
}

}  // namespace

Model build_model(const PolygonSoup& soup, const ModelOptions& options, const std::string& where) {
  const detail::SoupLocator locate(soup, where);
  const detail::Tolerances tolerance = detail::check_soup(soup, options, locate);
  std::vector<Polygon> polygons;
  {
    detail::Warnings warnings(where);
    const std::vector<int> welded = detail::weld_vertices(soup, tolerance.weld, locate, warnings);
    polygons = detail::clean_polygons(soup, welded, options, tolerance.planarity, locate, warnings);
    if (polygons.empty())
      throw std::runtime_error(
          where + ": no faces" +
          (soup.polygons.empty() ? std::string() : " left (all were degenerate)"));

    const auto& v = soup.vertices;
    std::vector<int> used;
    {
      std::vector<bool> is_used(v.size(), false);
      for (const auto& p : polygons)
        for (int i : p.loop) is_used[i] = true;
      for (size_t i = 0; i < v.size(); ++i)
        if (is_used[i]) used.push_back(static_cast<int>(i));
    }
    const VertexIndex index(v, used);
    for (auto& p : polygons) {
      insert_vertices_on_sides(p.loop, v, index, tolerance.planarity);
      for (auto& part : p.parts) insert_vertices_on_sides(part, v, index, tolerance.planarity);
    }
    detail::orient_polygons(polygons, v, options, locate, warnings);
  }
  const auto& v = soup.vertices;

  // Directed half-edges, each used once now that the polygons agree.
  std::unordered_map<std::uint64_t, int> half_edge_polygon;
  for (size_t k = 0; k < polygons.size(); ++k) {
    const auto& loop = polygons[k].loop;
    for (size_t i = 0; i < loop.size(); ++i)
      half_edge_polygon.emplace(key(loop[i], loop[(i + 1) % loop.size()]), static_cast<int>(k));
  }

  UnionFind groups(polygons.size());
  if (options.merge_coplanar) {
    for (const auto& [k, p] : half_edge_polygon) {
      const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
      auto reverse = half_edge_polygon.find(key(b, a));
      if (reverse != half_edge_polygon.end() &&
          coplanar(polygons[p], polygons[reverse->second], v, options, tolerance.planarity))
        groups.unite(p, reverse->second);
    }
  }

  Model model;
  model.source_path = where;
  model.vertices = v;
  std::unordered_map<int, int> face_of_group;
  std::vector<std::vector<int>> members;
  for (size_t k = 0; k < polygons.size(); ++k) {
    const int g = groups.find(static_cast<int>(k));
    auto [it, inserted] = face_of_group.emplace(g, static_cast<int>(members.size()));
    if (inserted) members.emplace_back();
    members[it->second].push_back(static_cast<int>(k));
  }
  std::vector<int> face_of_polygon(polygons.size());
  for (size_t f = 0; f < members.size(); ++f)
    for (int k : members[f]) face_of_polygon[k] = static_cast<int>(f);

  for (size_t f = 0; f < members.size(); ++f) {
    Face face;
    Eigen::Vector3d weighted_normal = Eigen::Vector3d::Zero(),
                    weighted_centroid = Eigen::Vector3d::Zero();
    double area = 0;
    std::vector<std::pair<int, int>> boundary;
    for (int k : members[f]) {
      const auto& p = polygons[k];
      weighted_normal += p.area * p.normal;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (int i : p.loop) centroid += v[i];
      weighted_centroid += p.area * centroid / static_cast<double>(p.loop.size());
      area += p.area;
      for (const auto& part : p.parts) face.convex_parts.push_back(part);
      for (size_t i = 0; i < p.loop.size(); ++i) {
        const int a = p.loop[i], b = p.loop[(i + 1) % p.loop.size()];
        auto reverse = half_edge_polygon.find(key(b, a));
        if (reverse == half_edge_polygon.end() ||
            face_of_polygon[reverse->second] != static_cast<int>(f))
          boundary.emplace_back(a, b);
      }
    }
    const Eigen::Vector3d n = weighted_normal.normalized();
    face.plane << n, -n.dot(weighted_centroid / area);
    std::vector<std::vector<int>> loops;
    try {
      loops = chain_loops(boundary);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(locate.polygon(polygons[members[f][0]].source) +
                               "cannot build the boundary of this face: " + e.what());
    }
    size_t outer = 0;
    for (size_t i = 1; i < loops.size(); ++i)
      if (signed_area(loops[i], v, n) > signed_area(loops[outer], v, n)) outer = i;
    face.vertices = loops[outer];
    for (size_t i = 0; i < loops.size(); ++i)
      if (i != outer) face.holes.push_back(loops[i]);
    model.faces.push_back(std::move(face));
  }

  // Edges: every side of a face loop, paired with the neighbouring face's reverse side.
  std::unordered_map<std::uint64_t, int> side_face;
  for (size_t f = 0; f < model.faces.size(); ++f) {
    auto add = [&](const std::vector<int>& loop) {
      for (size_t i = 0; i < loop.size(); ++i)
        side_face[key(loop[i], loop[(i + 1) % loop.size()])] = static_cast<int>(f);
    };
    add(model.faces[f].vertices);
    for (const auto& hole : model.faces[f].holes) add(hole);
  }
  std::unordered_map<std::uint64_t, int> edge_of;
  for (size_t f = 0; f < model.faces.size(); ++f) {
    auto add = [&](const std::vector<int>& loop) {
      for (size_t i = 0; i < loop.size(); ++i) {
        const int a = loop[i], b = loop[(i + 1) % loop.size()];
        if (edge_of.count(key(std::min(a, b), std::max(a, b)))) continue;
        Edge edge;
        edge.a = a;
        edge.b = b;
        edge.left_face = static_cast<int>(f);
        auto reverse = side_face.find(key(b, a));
        if (reverse != side_face.end()) {
          edge.right_face = reverse->second;
          const double c =
              model.faces[f].plane.head<3>().dot(model.faces[edge.right_face].plane.head<3>());
          edge.dihedral_angle = std::acos(std::clamp(c, -1.0, 1.0));
          edge.trackable = edge.dihedral_angle > options.feature_angle;
        } else {
          edge.trackable = true;
        }
        edge_of[key(std::min(a, b), std::max(a, b))] = static_cast<int>(model.edges.size());
        model.edges.push_back(edge);
      }
    };
    add(model.faces[f].vertices);
    for (const auto& hole : model.faces[f].holes) add(hole);
  }

  // Distinct planes, either orientation.
  for (size_t f = 0; f < model.faces.size(); ++f) {
    Face& face = model.faces[f];
    for (size_t p = 0; p < model.planes.size() && face.plane_index < 0; ++p) {
      const Eigen::Vector4d& e = model.planes[p].equation;
      if (std::abs(e.head<3>().dot(face.plane.head<3>())) < std::cos(options.coplanar_angle))
        continue;
      bool on_plane = true;
      for (int i : face.vertices)
        on_plane = on_plane && std::abs(e.head<3>().dot(v[i]) + e[3]) <= tolerance.planarity;
      if (on_plane) face.plane_index = static_cast<int>(p);
    }
    if (face.plane_index < 0) {
      face.plane_index = static_cast<int>(model.planes.size());
      model.planes.push_back({face.plane, {}});
    }
    model.planes[face.plane_index].faces.push_back(static_cast<int>(f));
  }

  if (model.trackable_edges().empty())
    throw std::runtime_error(
        where + ": nothing to track: no feature edge (every edge joins two faces at less than " +
        std::to_string(options.feature_angle * 180 / 3.14159265358979323846) + " degrees)");
  spdlog::debug("{}: {} faces, {} planes, {} edges ({} trackable)", where, model.faces.size(),
                model.planes.size(), model.edges.size(), model.trackable_edges().size());
  return model;
}

}  // namespace vigor::scene
