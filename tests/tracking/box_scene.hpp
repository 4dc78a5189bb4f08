#pragma once
// A box drawn by hand (exact anti-aliased polygons) and its visible edges: the scene of the
// tracking-step tests.
#include <array>
#include <numbers>
#include <set>
#include <vector>

#include "synthetic_images.hpp"
#include "vigor/edge_tracker/model_segment.hpp"
#include "vigor/geometry/se3.hpp"

namespace vigor::edge_tracker {

using geometry::CameraIntrinsics;
using geometry::CameraModel;
using geometry::Vector6d;

// A 0.16 x 0.12 x 0.08 m box, origin at its centre.
struct Box {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 4>> faces;  // CCW from outside
  std::vector<double> greys;
  Box() : Box(0.08, 0.06, 0.04) {}
  Box(double x, double y, double z) {  // half sizes
    v = {{-x, -y, -z}, {x, -y, -z}, {x, y, -z}, {-x, y, -z},
         {-x, -y, z},  {x, -y, z},  {x, y, z},  {-x, y, z}};
    faces = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
    greys = {90, 200, 150, 120, 170, 230};
  }
  bool faces_eye(int f, const Eigen::Isometry3d& camera_from_object) const {
    const auto& c = faces[f];
    const Eigen::Vector3d n = (v[c[1]] - v[c[0]]).cross(v[c[2]] - v[c[1]]);
    const Eigen::Vector3d eye = camera_from_object.inverse().translation();
    return n.dot(eye - v[c[0]]) > 0;
  }
  // Edges of the faces facing the eye, each once, with a fixed direction per edge id.
  std::vector<ModelSegment> visible_edges(const Eigen::Isometry3d& camera_from_object) const {
    std::vector<ModelSegment> out;
    std::set<std::pair<int, int>> seen;
    for (int f = 0; f < 6; ++f) {
      if (!faces_eye(f, camera_from_object)) continue;
      for (int i = 0; i < 4; ++i) {
        int a = faces[f][i], b = faces[f][(i + 1) % 4];
        if (a > b) std::swap(a, b);
        if (!seen.insert({a, b}).second) continue;
        out.push_back({a * 8 + b, v[a], v[b]});
      }
    }
    return out;
  }
  cv::Mat render(const CameraModel& camera, const Eigen::Isometry3d& camera_from_object) const {
    const auto& k = camera.intrinsics();
    return testing::render_polygons(k.width, k.height, polygons(camera, camera_from_object), 40, 8);
  }
  // The faces facing the camera as image polygons (to draw several boxes in one image).
  std::vector<testing::GreyPolygon> polygons(const CameraModel& camera,
                                             const Eigen::Isometry3d& camera_from_object) const {
    std::vector<testing::GreyPolygon> polygons;
    for (int f = 0; f < 6; ++f) {
      if (!faces_eye(f, camera_from_object)) continue;
      testing::GreyPolygon poly;
      poly.grey = greys[f];
      for (int i : faces[f]) {
        Eigen::Vector2d p;
        camera.project(camera_from_object * v[i], p);
        poly.corners.push_back(p);
      }
      polygons.push_back(poly);
    }
    return polygons;
  }
};

class BoxVisibility final : public VisibilitySource {
 public:
  BoxVisibility() = default;
  explicit BoxVisibility(Box b) : box(std::move(b)) {}
  std::vector<ModelSegment> visible_segments(const Eigen::Isometry3d& E,
                                             const CameraModel&) const override {
    return box.visible_edges(E);
  }
  Box box;
};

inline const Eigen::Isometry3d kTruth =
    geometry::from_translation_rotvec({0.01, -0.005, 0.45}, {2.5, 0.6, 0.3});

inline Eigen::Isometry3d offset_pose(double mm, double deg) {
  Vector6d xi;
  xi << 0.6, -0.5, 0.62, 0.3, 0.8, -0.52;
  xi.head<3>() = xi.head<3>().normalized() * mm * 1e-3;
  xi.tail<3>() = xi.tail<3>().normalized() * deg * std::numbers::pi / 180;
  return kTruth * geometry::se3_exp(xi);
}

struct Errors {
  double mm, deg;
};
inline Errors errors(const Eigen::Isometry3d& E) {
  return {
      1e3 * (E.translation() - kTruth.translation()).norm(),
      geometry::so3_log(E.linear() * kTruth.linear().transpose()).norm() * 180 / std::numbers::pi};
}

}  // namespace vigor::edge_tracker
