#pragma once
// The forgiving first half of build_model: what a CAD export gets wrong and can be repaired
// (duplicate vertices, degenerate and non-planar polygons, inconsistent winding), each with a
// warning, and what cannot (refused, naming the file and line).

#include <Eigen/Core>
#include <algorithm>
#include <map>
#include <string>
#include <vector>
#include <vigor/scene/model.hpp>

namespace vigor::scene::detail {

// "<file>:<line>: " of a soup's vertices and polygons, for messages.
class SoupLocator {
 public:
  SoupLocator(const PolygonSoup& soup, const std::string& where) : soup_(soup), where_(where) {}
  std::string vertex(size_t i) const { return at(soup_.vertex_lines, soup_.vertex_sources, i); }
  std::string polygon(size_t k) const { return at(soup_.polygon_lines, soup_.polygon_sources, k); }
  // "line 12" for the file being built, "<other file>:12" for an included one, "" if unknown.
  std::string vertex_line(size_t i) const;
  // The file alone (first of several for a hierarchical model).
  std::string file() const { return where_ + ": "; }

 private:
  std::string at(const std::vector<int>& lines, const std::vector<int>& sources,
                 size_t index) const;
  const PolygonSoup& soup_;
  const std::string& where_;
};

// Warnings of one kind are printed for the first few occurrences, then counted: an STL export of
// a million triangles must not flood the log.
class Warnings {
 public:
  explicit Warnings(std::string where) : where_(std::move(where)) {}
  ~Warnings();
  Warnings(const Warnings&) = delete;
  Warnings& operator=(const Warnings&) = delete;
  void add(const std::string& kind, const std::string& message);
  const std::string& where() const { return where_; }

 private:
  static constexpr int kShown = 10;
  std::string where_;
  std::map<std::string, int> counts_;
};

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) {
    for (size_t i = 0; i < n; ++i) parent[i] = static_cast<int>(i);
  }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

// Vertices sorted by x, to find those near a segment or a point without an O(n^2) scan.
class VertexIndex {
 public:
  VertexIndex(const std::vector<Eigen::Vector3d>& vertices, std::vector<int> used);
  template <class F>
  void for_each_in_x(double lo, double hi, F&& f) const {
    auto first = std::lower_bound(order_.begin(), order_.end(), lo,
                                  [&](int v, double x) { return vertices_[v].x() < x; });
    for (auto it = first; it != order_.end() && vertices_[*it].x() <= hi; ++it) f(*it);
  }

 private:
  const std::vector<Eigen::Vector3d>& vertices_;
  std::vector<int> order_;
};

// A planar input polygon, ready for merging.
struct Polygon {
  std::vector<int> loop;
  std::vector<std::vector<int>> parts;  // convex, tiling the polygon
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double d = 0;
  double area = 0;
  size_t source = 0;  // index of the soup polygon it came from
};

struct Tolerances {
  double planarity = 0;  // metres
  double weld = 0;       // metres
};

// Refuses NaN/inf coordinates and indices out of range; the tolerances of a model this size.
Tolerances check_soup(const PolygonSoup& soup, const ModelOptions& options,
                      const SoupLocator& locate);

// For each vertex, the vertex it is welded to (the lowest index within `tolerance`).
std::vector<int> weld_vertices(const PolygonSoup& soup, double tolerance, const SoupLocator& locate,
                               Warnings& warnings);

// The soup's polygons re-indexed through `welded`, degenerate ones dropped and non-planar ones
// triangulated; convex parts computed. Throws on self-intersecting polygons.
std::vector<Polygon> clean_polygons(const PolygonSoup& soup, const std::vector<int>& welded,
                                    const ModelOptions& options, double planarity_tolerance,
                                    const SoupLocator& locate, Warnings& warnings);

// Turns polygons over so that neighbours agree and closed surfaces face outwards (or refuses, if
// !options.repair_orientation). Throws on edges shared by more than two polygons.
void orient_polygons(std::vector<Polygon>& polygons, const std::vector<Eigen::Vector3d>& vertices,
                     const ModelOptions& options, const SoupLocator& locate, Warnings& warnings);

}  // namespace vigor::scene::detail
