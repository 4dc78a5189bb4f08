#include <fstream>
#include <iomanip>
#include <stdexcept>

#include <vigor/scene/model.hpp>

#include "polygon.hpp"

namespace vigor::scene {

Eigen::AlignedBox3d Model::bounding_box() const {
  Eigen::AlignedBox3d box;
  for (const auto& face : faces)
    for (int i : face.vertices) box.extend(vertices[i]);
  return box;
}

std::vector<int> Model::trackable_edges() const {
  std::vector<int> result;
  for (size_t i = 0; i < edges.size(); ++i)
    if (edges[i].trackable) result.push_back(static_cast<int>(i));
  return result;
}

double Model::face_area(int face) const {
  double area = 0;
  for (const auto& part : faces.at(face).convex_parts) {
    detail::Points points;
    for (int i : part) points.push_back(vertices[i]);
    area += 0.5 * detail::newell_normal(points).norm();
  }
  return area;
}

void Model::export_cao(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  // .cao faces are simple loops (CCW seen from outside, as ours); a face with holes is written as
  // its convex parts, whose diagonals ViSP will then also treat as edges.
  std::vector<std::vector<int>> loops;
  for (const auto& face : faces) {
    if (face.holes.empty()) {
      loops.push_back(face.vertices);
    } else {
      for (const auto& part : face.convex_parts) loops.push_back(part);
    }
  }
  out << "V1\n# Model '" << name << "' from " << source_path << " (vigor_scene export)\n";
  out << "# 3D Points\n" << vertices.size() << "\n" << std::setprecision(9);
  for (const auto& v : vertices) out << v.x() << " " << v.y() << " " << v.z() << "\n";
  out << "# 3D Lines\n0\n# Faces from 3D lines\n0\n# Faces from 3D points\n" << loops.size() << "\n";
  for (const auto& loop : loops) {
    out << loop.size();
    for (int i : loop) out << " " << i;
    out << "\n";
  }
  out << "# 3D cylinders\n0\n# 3D circles\n0\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace vigor::scene
