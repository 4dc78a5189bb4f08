#include "model_repair.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

#include "polygon.hpp"

namespace vigor::scene::detail {
namespace {

std::uint64_t undirected_key(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b)),
             hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

// "1.23e-05 m": deviations span micrometres to millimetres, fixed decimals would hide them.
std::string metres(double x) { return fmt::format("{:.3g} m", x); }

// A planar polygon from a loop whose normal is known; `parts` is left to the caller.
Polygon make_planar(const std::vector<int>& loop, const Points& points,
                    const Eigen::Vector3d& newell, size_t source) {
  Polygon polygon;
  polygon.loop = loop;
  polygon.area = 0.5 * newell.norm();
  polygon.normal = newell.normalized();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  polygon.d = -polygon.normal.dot(centroid / static_cast<double>(points.size()));
  polygon.source = source;
  return polygon;
}

// Ear clipping about n, refusing a loop that is not simple: either no ear is left or the ears
// (projected on n) do not add up to the loop's projected area.
std::vector<std::array<int, 3>> triangulate(const Points& points, const Eigen::Vector3d& n,
                                            double area, const std::string& here) {
  std::vector<std::array<int, 3>> triangles;
  const bool clipped = ear_clip(points, n, triangles);
  double ears = 0;
  for (const auto& t : triangles)
    ears += 0.5 * (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]).dot(n);
  if (!clipped || std::abs(ears - area) > 1e-9 * area)
    throw std::runtime_error(here + "face is not a simple polygon (self-intersecting)");
  return triangles;
}

void turn_over(Polygon& polygon) {
  std::reverse(polygon.loop.begin(), polygon.loop.end());
  for (auto& part : polygon.parts) std::reverse(part.begin(), part.end());
  polygon.normal = -polygon.normal;
  polygon.d = -polygon.d;
}

double signed_volume(const Polygon& polygon, const std::vector<Eigen::Vector3d>& v) {
  double volume = 0;
  for (const auto& part : polygon.parts)
    for (size_t i = 1; i + 1 < part.size(); ++i)
      volume += v[part[0]].dot(v[part[i]].cross(v[part[i + 1]])) / 6.0;
  return volume;
}

}  // namespace

std::string SoupLocator::at(const std::vector<int>& lines, const std::vector<int>& sources,
                            size_t index) const {
  std::string file = where_;
  if (index < sources.size() && sources[index] >= 0 &&
      static_cast<size_t>(sources[index]) < soup_.sources.size())
    file = soup_.sources[sources[index]];
  if (index < lines.size() && lines[index] > 0)
    return file + ":" + std::to_string(lines[index]) + ": ";
  return file + ": ";
}

std::string SoupLocator::vertex_line(size_t i) const {
  if (i >= soup_.vertex_lines.size() || soup_.vertex_lines[i] <= 0) return "";
  const std::string line = std::to_string(soup_.vertex_lines[i]);
  if (i < soup_.vertex_sources.size() && soup_.vertex_sources[i] >= 0 &&
      static_cast<size_t>(soup_.vertex_sources[i]) < soup_.sources.size() &&
      soup_.sources[soup_.vertex_sources[i]] != where_)
    return soup_.sources[soup_.vertex_sources[i]] + ":" + line;
  return "line " + line;
}

Warnings::~Warnings() {
  try {
    for (const auto& [kind, count] : counts_)
      if (count > kShown) spdlog::warn("{}: ... {} more: {}", where_, count - kShown, kind);
  } catch (...) {
  }
}

void Warnings::add(const std::string& kind, const std::string& message) {
  if (++counts_[kind] <= kShown) spdlog::warn("{}", message);
}

VertexIndex::VertexIndex(const std::vector<Eigen::Vector3d>& vertices, std::vector<int> used)
    : vertices_(vertices), order_(std::move(used)) {
  std::sort(order_.begin(), order_.end(),
            [&](int a, int b) { return vertices_[a].x() < vertices_[b].x(); });
}

Tolerances check_soup(const PolygonSoup& soup, const ModelOptions& options,
                      const SoupLocator& locate) {
  const auto& v = soup.vertices;
  for (size_t i = 0; i < v.size(); ++i)
    if (!v[i].allFinite())
      throw std::runtime_error(locate.vertex(i) + "vertex coordinate is NaN or infinite");
  const int count = static_cast<int>(v.size());
  Eigen::AlignedBox3d box;
  for (size_t k = 0; k < soup.polygons.size(); ++k)
    for (int i : soup.polygons[k]) {
      if (i < 0 || i >= count)
        throw std::runtime_error(locate.polygon(k) + "vertex index " + std::to_string(i + 1) +
                                 " out of range (1.." + std::to_string(count) + ")");
      box.extend(v[i]);
    }
  const double diagonal = box.isEmpty() ? 0.0 : box.diagonal().norm();
  return {std::max(options.planarity_tolerance, options.planarity_tolerance_relative * diagonal),
          std::max(options.duplicate_vertex_tolerance,
                   options.duplicate_vertex_tolerance_relative * diagonal)};
}

std::vector<int> weld_vertices(const PolygonSoup& soup, double tolerance, const SoupLocator& locate,
                               Warnings& warnings) {
  const auto& v = soup.vertices;
  std::vector<bool> is_used(v.size(), false);
  for (const auto& polygon : soup.polygons)
    for (int i : polygon) is_used[i] = true;
  std::vector<int> used;
  for (size_t i = 0; i < v.size(); ++i)
    if (is_used[i]) used.push_back(static_cast<int>(i));
  UnionFind classes(v.size());
  const VertexIndex index(v, used);
  for (int i : used)
    index.for_each_in_x(v[i].x() - tolerance, v[i].x() + tolerance, [&](int j) {
      if (j > i && (v[j] - v[i]).norm() <= tolerance) classes.unite(i, j);
    });
  // The lowest index of each class keeps the vertex numbering of the file where it can.
  std::vector<int> lowest(v.size(), -1), welded(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    int& first = lowest[classes.find(static_cast<int>(i))];
    if (first < 0) first = static_cast<int>(i);
    welded[i] = first;
  }
  int count = 0, example = -1;
  for (int i : used)
    if (welded[i] != i) {
      ++count;
      if (example < 0) example = i;
    }
  if (count > 0) {
    const std::string first = locate.vertex_line(static_cast<size_t>(example));
    const std::string onto = locate.vertex_line(static_cast<size_t>(welded[example]));
    warnings.add("duplicate vertices",
                 locate.file() + std::to_string(count) + " duplicate vertices (closer than " +
                     metres(tolerance) + ") welded" +
                     (first.empty() ? std::string() : ", the first " + first + " onto " + onto));
  }
  return welded;
}

std::vector<Polygon> clean_polygons(const PolygonSoup& soup, const std::vector<int>& welded,
                                    const ModelOptions& options, double planarity_tolerance,
                                    const SoupLocator& locate, Warnings& warnings) {
  std::vector<Polygon> polygons;
  polygons.reserve(soup.polygons.size());
  for (size_t k = 0; k < soup.polygons.size(); ++k) {
    const std::string here = locate.polygon(k);
    std::vector<int> loop;
    for (int i : soup.polygons[k])
      if (loop.empty() || loop.back() != welded[i]) loop.push_back(welded[i]);
    while (loop.size() > 1 && loop.front() == loop.back()) loop.pop_back();
    if (loop.size() < 3) {
      warnings.add("degenerate faces dropped",
                   here + "degenerate face (fewer than 3 distinct vertices): dropped");
      continue;
    }
    if (loop.size() != soup.polygons[k].size())
      warnings.add("repeated vertices removed",
                   here + "face repeats a vertex consecutively: the repeat is removed");
    std::vector<int> sorted = loop;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      warnings.add("degenerate faces dropped",
                   here + "degenerate face (a vertex repeated): dropped");
      continue;
    }
    Points points;
    for (int i : loop) points.push_back(soup.vertices[i]);
    const Eigen::Vector3d newell = newell_normal(points);
    const double area = 0.5 * newell.norm();
    if (!(area > options.min_face_area)) {
      warnings.add("degenerate faces dropped",
                   here + "degenerate face (zero area, collinear vertices): dropped");
      continue;
    }
    const Eigen::Vector3d n = newell.normalized();
    const double error = planarity_error(points, n);
    if (error <= planarity_tolerance) {
      Polygon polygon = make_planar(loop, points, newell, k);
      if (is_convex(points, n)) {
        polygon.parts.push_back(loop);
      } else {
        for (const auto& t : triangulate(points, n, area, here))
          polygon.parts.push_back({loop[t[0]], loop[t[1]], loop[t[2]]});
      }
      polygons.push_back(std::move(polygon));
      continue;
    }
    // Triangles of the loop projected on its best-fit plane run the same way as the loop.
    const auto triangles = triangulate(points, n, area, here);
    warnings.add("non-planar faces triangulated",
                 here + "non-planar face: a vertex is " + metres(error) +
                     " from its best-fit plane (tolerance " + metres(planarity_tolerance) +
                     "): split into " + std::to_string(triangles.size()) + " triangles");
    for (const auto& t : triangles) {
      const std::vector<int> triangle = {loop[t[0]], loop[t[1]], loop[t[2]]};
      const Points corners = {points[t[0]], points[t[1]], points[t[2]]};
      const Eigen::Vector3d normal = newell_normal(corners);
      if (!(0.5 * normal.norm() > options.min_face_area)) continue;
      Polygon polygon = make_planar(triangle, corners, normal, k);
      polygon.parts.push_back(triangle);
      polygons.push_back(std::move(polygon));
    }
  }
  return polygons;
}

void orient_polygons(std::vector<Polygon>& polygons, const std::vector<Eigen::Vector3d>& vertices,
                     const ModelOptions& options, const SoupLocator& locate, Warnings& warnings) {
  // Each undirected side: the polygons using it, and whether they run from its lower vertex.
  std::unordered_map<std::uint64_t, std::vector<std::pair<int, bool>>> sides;
  for (size_t k = 0; k < polygons.size(); ++k) {
    const auto& loop = polygons[k].loop;
    for (size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      sides[undirected_key(a, b)].emplace_back(static_cast<int>(k), a < b);
    }
  }
  auto where_of = [&](int k) {
    std::string text = locate.polygon(polygons[k].source);
    return text.substr(0, text.size() - 2);
  };
  // Neighbours across a side, and whether they run the same way along it (one must turn over).
  std::vector<std::vector<std::pair<int, bool>>> neighbours(polygons.size());
  for (const auto& [key, users] : sides) {
    const int lo = static_cast<int>(key >> 32), hi = static_cast<int>(key & 0xffffffffu);
    if (users.size() > 2) {
      std::string list;
      for (const auto& [k, forward] : users) list += (list.empty() ? "" : ", ") + where_of(k);
      throw std::runtime_error(locate.polygon(polygons[users[2].first].source) + "edge v " +
                               std::to_string(lo + 1) + " - v " + std::to_string(hi + 1) +
                               " is shared by " + std::to_string(users.size()) + " faces (" + list +
                               "): an edge may join only two faces");
    }
    if (users.size() < 2 || users[0].first == users[1].first) continue;
    const bool same = users[0].second == users[1].second;
    if (same && !options.repair_orientation) {
      const int a = users[1].second ? lo : hi, b = users[1].second ? hi : lo;
      throw std::runtime_error(
          locate.polygon(polygons[users[1].first].source) + "edge v " + std::to_string(a + 1) +
          " - v " + std::to_string(b + 1) + " is used in the same direction by another face (" +
          where_of(users[0].first) +
          "): faces must all run counter-clockwise seen from outside, and an edge may join "
          "only two faces");
    }
    neighbours[users[0].first].emplace_back(users[1].first, same);
    neighbours[users[1].first].emplace_back(users[0].first, same);
  }

  std::vector<int> flip(polygons.size(), -1);
  for (size_t start = 0; start < polygons.size(); ++start) {
    if (flip[start] >= 0) continue;
    std::vector<int> component = {static_cast<int>(start)};
    flip[start] = 0;
    for (size_t next = 0; next < component.size(); ++next) {
      const int p = component[next];
      for (const auto& [q, same] : neighbours[p]) {
        const int wanted = flip[p] ^ static_cast<int>(same);
        if (flip[q] < 0) {
          flip[q] = wanted;
          component.push_back(q);
        } else if (flip[q] != wanted) {
          throw std::runtime_error(
              locate.polygon(polygons[q].source) +
              "the faces around this one cannot be oriented consistently (a one-sided surface)");
        }
      }
    }
    // The winding most of the surface (by area) was written with is taken as the intended one.
    double kept = 0, turned = 0;
    for (int k : component) (flip[k] ? turned : kept) += polygons[k].area;
    if (turned > kept)
      for (int k : component) flip[k] ^= 1;
    int minority = 0, first = -1;
    for (int k : component)
      if (flip[k]) {
        ++minority;
        if (first < 0) first = k;
      }
    if (minority > 0)
      warnings.add(
          "faces turned over",
          locate.polygon(polygons[first].source) + std::to_string(minority) + " of " +
              std::to_string(component.size()) +
              " connected faces ran against their neighbours (this one first): turned over");
    bool closed = true;
    double volume = 0;
    for (int k : component) {
      const auto& loop = polygons[k].loop;
      for (size_t i = 0; i < loop.size() && closed; ++i)
        closed = sides[undirected_key(loop[i], loop[(i + 1) % loop.size()])].size() == 2;
      volume += (flip[k] ? -1.0 : 1.0) * signed_volume(polygons[k], vertices);
    }
    if (closed && volume < 0) {
      if (!options.repair_orientation)
        throw std::runtime_error(
            locate.file() +
            "faces run clockwise seen from outside (the closed surface's normals point inwards)");
      warnings.add("closed surfaces turned over",
                   locate.polygon(polygons[start].source) + "the closed surface of " +
                       std::to_string(component.size()) +
                       " faces through this one had its normals pointing inwards: turned over");
      for (int k : component) flip[k] ^= 1;
    }
  }
  for (size_t k = 0; k < polygons.size(); ++k)
    if (flip[k]) turn_over(polygons[k]);
}

}  // namespace vigor::scene::detail
