#include "planar_target.hpp"

#include <algorithm>
#include <cmath>

#include "polygon.hpp"

namespace vigor::scene {

Eigen::Vector3d sector_origin(const PlanarTarget& target) {
  const Eigen::Vector3d n = target.normal.normalized();
  const Eigen::Vector3d helper =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return helper.cross(n).normalized();
}

namespace detail {
namespace {

// Polygon steps per sector along each arc: 48 round a circle of 8 sectors, whose inscribed
// polygon lies within 0.2 % of the radius (0.05 px at the 24 px outer edge of a code ring,
// 0.015 px at a 7 px centre disk, whose centroid it does not move). Twice as many double the
// drawing time (about 4 against 1.8 ms for the cell's 28 targets in a 1024 x 768 view) and leave
// the detected centres' median error as it is (0.023 px without noise; the max 0.06 instead of
// 0.08 px).
constexpr int kArcStepsPerSector = 6;
constexpr double kNear = 1e-3;  // m

}  // namespace

int face_of_target(const Model& model, const PlanarTarget& target, double tolerance) {
  const Eigen::Vector3d n = target.normal.normalized();
  for (std::size_t f = 0; f < model.faces.size(); ++f) {
    const Face& face = model.faces[f];
    const Eigen::Vector3d m = face.plane.head<3>();
    if (m.dot(n) < std::cos(2.0 * M_PI / 180) ||
        std::abs(m.dot(target.centre) + face.plane[3]) > tolerance) {
      continue;
    }
    for (const auto& part : face.convex_parts) {
      bool inside = true;
      for (std::size_t i = 0; i < part.size() && inside; ++i) {
        const Eigen::Vector3d& p = model.vertices[part[i]];
        const Eigen::Vector3d& q = model.vertices[part[(i + 1) % part.size()]];
        inside = (q - p).cross(target.centre - p).dot(m) >= -1e-12;
      }
      if (inside) return static_cast<int>(f);
    }
  }
  return -1;
}

std::optional<ProjectedTarget> project_target(const PlanarTarget& target,
                                              const Eigen::Isometry3d& camera_from_object,
                                              const PinholeView& pinhole, double white_grey,
                                              double black_grey) {
  const Eigen::Vector3d n = target.normal.normalized();
  const Eigen::Vector3d eye = camera_from_object.inverse().translation();
  if (n.dot(eye - target.centre) <= 0) return std::nullopt;
  // The plane's axes: u where sector 0 starts, v = n x u, so that angles from u towards v run
  // counter-clockwise about n.
  const Eigen::Vector3d u = sector_origin(target), v = n.cross(u);
  const int sectors = std::clamp(target.sectors, 1, 32);
  const int steps = sectors * kArcStepsPerSector;
  bool behind = false;
  // Vertex i of the circle of `radii` radius, projected.
  auto point = [&](int i, double radii) {
    const double a = 2 * M_PI * i / steps;
    const Eigen::Vector3d p =
        camera_from_object *
        (target.centre + radii * target.radius * (std::cos(a) * u + std::sin(a) * v));
    behind = behind || p.z() < kNear;
    return pinhole.project(p);
  };
  auto circle = [&](double radii) {
    std::vector<Eigen::Vector2d> out;
    for (int i = 0; i < steps; ++i) out.push_back(point(i, radii));
    return out;
  };
  ProjectedTarget out;
  out.pieces.push_back(circle(target.backing));
  out.greys.push_back(black_grey);
  out.pieces.push_back(circle(1.0));
  out.greys.push_back(white_grey);
  for (int k = 0; k < sectors; ++k) {
    if (!((target.code >> k) & 1u)) continue;
    for (int j = 0; j < kArcStepsPerSector; ++j) {
      const int i = k * kArcStepsPerSector + j;
      out.pieces.push_back({point(i, target.ring_inner), point(i, target.ring_outer),
                            point(i + 1, target.ring_outer), point(i + 1, target.ring_inner)});
      out.greys.push_back(white_grey);
    }
  }
  if (behind) return std::nullopt;
  return out;
}

void draw_target(ImagePipeline& pipeline, const ProjectedTarget& target,
                 const std::vector<Eigen::Vector2d>* window) {
  std::vector<Eigen::Vector2d> piece;
  for (std::size_t i = 0; i < target.pieces.size(); ++i) {
    piece = target.pieces[i];
    if (window) clip_to_convex(piece, *window);
    if (piece.size() >= 3) pipeline.fill_image_polygon(piece, target.greys[i]);
  }
}

}  // namespace detail
}  // namespace vigor::scene
