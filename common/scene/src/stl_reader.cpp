// STL, binary or ASCII: a triangle soup that build_model welds and merges back into the polygon
// faces of the CAD model.

#include <spdlog/fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>
#include <vigor/scene/model.hpp>

#include "reader_support.hpp"

namespace vigor::scene {
namespace {

using detail::LineError;
using detail::split_whitespace;

static_assert(std::endian::native == std::endian::little,
              "binary STL is read as little-endian floats");

// Triangles as read, sharing the vertices whose coordinates are exactly equal (how STL shares
// them); build_model welds the nearly equal ones, with a warning.
struct Triangles {
  PolygonSoup soup;
  std::map<std::array<double, 3>, int> index_of;
  int facets = 0, normals_disagree = 0, normals_given = 0;

  int vertex(const Eigen::Vector3d& p, int line) {
    auto [it, inserted] = index_of.emplace(std::array<double, 3>{p.x(), p.y(), p.z()},
                                           static_cast<int>(soup.vertices.size()));
    if (inserted) {
      soup.vertices.push_back(p);
      if (line > 0) soup.vertex_lines.push_back(line);
    }
    return it->second;
  }

  // The stored normal is only compared with the right-hand rule's, which decides.
  void add(const std::vector<Eigen::Vector3d>& corners, const Eigen::Vector3d& normal, int line) {
    std::vector<int> polygon;
    for (const auto& p : corners) polygon.push_back(vertex(p, line));
    soup.polygons.push_back(std::move(polygon));
    if (line > 0) soup.polygon_lines.push_back(line);
    ++facets;
    const Eigen::Vector3d right_hand = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
    if (normal.squaredNorm() > 0 && right_hand.squaredNorm() > 0) {
      ++normals_given;
      if (normal.dot(right_hand) < 0) ++normals_disagree;
    }
  }
};

std::uint32_t read_u32(const char* p) {
  std::uint32_t value;
  std::memcpy(&value, p, sizeof value);
  return value;
}

Eigen::Vector3d read_vector(const char* p) {
  float xyz[3];
  std::memcpy(xyz, p, sizeof xyz);
  return {xyz[0], xyz[1], xyz[2]};
}

void read_binary(const std::string& path, const std::string& data, Triangles& triangles) {
  const std::uint32_t count = read_u32(data.data() + 80);
  for (std::uint32_t i = 0; i < count; ++i) {
    const char* facet = data.data() + 84 + 50 * static_cast<size_t>(i);
    const Eigen::Vector3d normal = read_vector(facet);
    std::vector<Eigen::Vector3d> corners = {read_vector(facet + 12), read_vector(facet + 24),
                                            read_vector(facet + 36)};
    for (const auto& p : corners)
      if (!p.allFinite())
        throw std::runtime_error(path + ": triangle " + std::to_string(i) +
                                 ": vertex coordinate is NaN or infinite");
    triangles.add(corners, normal.allFinite() ? normal : Eigen::Vector3d::Zero(), 0);
  }
}

// solid [name] { facet normal nx ny nz / outer loop / vertex x y z (3) / endloop / endfacet }
// endsolid [name], possibly several solids in one file.
std::string read_ascii(const std::string& path, const std::string& data, Triangles& triangles) {
  std::vector<std::pair<int, std::vector<std::string_view>>> records;
  {
    int number = 0;
    size_t start = 0;
    while (start < data.size()) {
      size_t end = data.find('\n', start);
      if (end == std::string::npos) end = data.size();
      ++number;
      auto tokens = split_whitespace(std::string_view(data).substr(start, end - start));
      if (!tokens.empty()) records.emplace_back(number, std::move(tokens));
      start = end + 1;
    }
  }
  std::string name;
  size_t r = 0;
  const int last_line = records.empty() ? 1 : records.back().first;
  auto next = [&](const std::string& wanted) -> const std::vector<std::string_view>& {
    if (r >= records.size())
      LineError(path, last_line).fail("file ends where '" + wanted + "' was expected");
    return records[r++].second;
  };
  auto error = [&]() { return LineError(path, records[r - 1].first); };
  auto expect = [&](const std::vector<std::string_view>& tokens, std::string_view first,
                    std::string_view second, size_t numbers) {
    const bool match =
        tokens[0] == first && (second.empty() || (tokens.size() > 1 && tokens[1] == second));
    const std::string wanted =
        second.empty() ? std::string(first) : fmt::format("{} {}", first, second);
    if (!match)
      error().fail(fmt::format("expected '{}', got '{}'", wanted, fmt::join(tokens, " ")));
    const size_t skip = second.empty() ? 1 : 2;
    if (tokens.size() != skip + numbers)
      error().fail("'" + wanted + "' expects " + std::to_string(numbers) + " numbers, got " +
                   std::to_string(tokens.size() - skip));
  };
  auto vector_at = [&](const std::vector<std::string_view>& tokens, size_t first) {
    const LineError e = error();
    return Eigen::Vector3d(detail::parse_number(tokens[first], e),
                           detail::parse_number(tokens[first + 1], e),
                           detail::parse_number(tokens[first + 2], e));
  };
  while (r < records.size()) {
    const auto& solid = next("solid");
    if (solid[0] != "solid") error().fail("expected 'solid', got '" + std::string(solid[0]) + "'");
    if (name.empty() && solid.size() > 1) name = std::string(solid[1]);
    while (true) {
      const auto& tokens = next("facet normal' or 'endsolid");
      if (tokens[0] == "endsolid") break;
      expect(tokens, "facet", "normal", 3);
      const int line = records[r - 1].first;
      const Eigen::Vector3d normal = vector_at(tokens, 2);
      expect(next("outer loop"), "outer", "loop", 0);
      std::vector<Eigen::Vector3d> corners;
      while (true) {
        const auto& vertex = next("vertex' or 'endloop");
        if (vertex[0] == "endloop") break;
        expect(vertex, "vertex", "", 3);
        corners.push_back(vector_at(vertex, 1));
      }
      if (corners.size() != 3)
        error().fail("a facet needs 3 vertices, got " + std::to_string(corners.size()));
      expect(next("endfacet"), "endfacet", "", 0);
      triangles.add(corners, normal, line);
    }
  }
  if (triangles.facets == 0 && records.empty()) LineError(path, 1).fail("empty file");
  return name;
}

bool starts_with_solid(const std::string& data) {
  const size_t first = data.find_first_not_of(" \t\r\n");
  return first != std::string::npos && data.compare(first, 5, "solid") == 0;
}

}  // namespace

Model load_stl(const std::string& path, const ModelOptions& options) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open file");
  const std::string data((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  Triangles triangles;
  std::string name;
  // Binary headers may begin with "solid" too: the size, exact for binary files, decides.
  const bool binary_size =
      data.size() >= 84 &&
      84 + 50 * static_cast<std::uint64_t>(read_u32(data.data() + 80)) == data.size();
  // ASCII STL is text: a NUL after the header means a binary file that begins with "solid" and
  // whose size is wrong (truncated), which the ASCII parser would only call malformed.
  const bool text = data.find('\0', std::min<size_t>(80, data.size())) == std::string::npos;
  if (binary_size) {
    read_binary(path, data, triangles);
  } else if (starts_with_solid(data) && text) {
    name = read_ascii(path, data, triangles);
  } else if (data.size() < 84) {
    throw std::runtime_error(
        path + ": not an STL file: " + std::to_string(data.size()) +
        " bytes, too short for a binary STL (84 bytes of header and count) and not ASCII "
        "(does not begin with 'solid')");
  } else {
    const std::uint64_t count = read_u32(data.data() + 80);
    throw std::runtime_error(path + ": binary STL of " + std::to_string(count) +
                             " triangles must be 84 + 50 x " + std::to_string(count) + " = " +
                             std::to_string(84 + 50 * count) + " bytes, the file has " +
                             std::to_string(data.size()) + " bytes (truncated or not an STL file)");
  }
  if (triangles.facets == 0)
    throw std::runtime_error(path + ": no faces (an STL file with no triangle)");
  if (2 * triangles.normals_disagree > triangles.normals_given)
    spdlog::warn(
        "{}: {} of {} facets' stored normals disagree with their vertex order: the orientation "
        "follows the "
        "vertex order (right-hand rule)",
        path, triangles.normals_disagree, triangles.normals_given);
  Model model = build_model(triangles.soup, options, path);
  detail::finish_model(model, path, name);
  return model;
}

}  // namespace vigor::scene
