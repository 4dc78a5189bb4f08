// The paper's method (§2.3.2): fragment ids painted into a layer map in BSP order, then the map is
// sampled along each projected edge; where it shows one of the edge's own faces the edge is visible.
// Works in the undistorted pinhole image (visibility does not depend on the lens distortion).

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "polygon.hpp"
#include "visibility_common.hpp"

namespace vigor::scene::detail {
namespace {

constexpr int kShift = 8;  // fillPoly fixed-point bits

struct Pinhole {
  double fx, fy, skew, cx, cy;
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    const double x = p.x() / p.z(), y = p.y() / p.z();
    return {fx * x + skew * y + cx, fy * y + cy};
  }
};

}  // namespace

std::vector<VisibleSegment> visible_layer_map(const BspTree& tree, const Eigen::Isometry3d& camera_from_object,
                                              const geometry::CameraModel& camera, const VisibilityOptions& options) {
  const Model& model = tree.model();
  const auto& k = camera.intrinsics();
  const Pinhole pinhole{k.fx, k.fy, k.skew, k.cx, k.cy};
  const Eigen::Vector3d eye = camera_from_object.inverse().translation();
  const auto& fragments = tree.fragments();

  // Painter's order: back to front, each fragment overwriting what is behind it (the same map the
  // paper's stencil buffer gives front to back).
  thread_local cv::Mat layers;
  layers.create(k.height, k.width, CV_32S);
  layers.setTo(cv::Scalar(-1));
  std::vector<Eigen::Vector2d> projected;
  std::vector<cv::Point> polygon;
  for (int index : tree.back_to_front(eye)) {
    const Fragment& fragment = fragments[index];
    projected.clear();
    const size_t count = fragment.points.size();
    for (size_t i = 0; i < count; ++i) {
      const Eigen::Vector3d p = camera_from_object * fragment.points[i];
      const Eigen::Vector3d q = camera_from_object * fragment.points[(i + 1) % count];
      if (p.z() >= options.near_plane) projected.push_back(pinhole.project(p));
      if ((p.z() >= options.near_plane) != (q.z() >= options.near_plane))
        projected.push_back(pinhole.project(p + (options.near_plane - p.z()) / (q.z() - p.z()) * (q - p)));
    }
    // A guard band around the image keeps the fixed-point coordinates in range.
    clip_to_rectangle(projected, -k.width, -k.height, 2.0 * k.width, 2.0 * k.height);
    if (projected.size() < 3) continue;
    polygon.clear();
    for (const auto& u : projected)
      polygon.emplace_back(static_cast<int>(std::lround(u.x() * (1 << kShift))), static_cast<int>(std::lround(u.y() * (1 << kShift))));
    cv::fillPoly(layers, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(fragment.face), cv::LINE_8, kShift);
  }

  std::vector<VisibleSegment> segments;
  for (size_t e = 0; e < model.edges.size(); ++e) {
    const Edge& edge = model.edges[e];
    if (!edge.trackable) continue;
    const Eigen::Vector3d a_object = model.vertices[edge.a], b_object = model.vertices[edge.b];
    const Eigen::Vector3d a = camera_from_object * a_object, b = camera_from_object * b_object;
    Interval range;
    if (!near_interval(a, b, options.near_plane, range)) continue;
    const Eigen::Vector3d a_near = a + range.lo * (b - a), b_near = a + range.hi * (b - a);
    const Eigen::Vector2d ua = pinhole.project(a_near), ub = pinhole.project(b_near);
    const double pixels = (ub - ua).norm();
    if (pixels < 1e-9) continue;
    const Eigen::Vector2d normal = Eigen::Vector2d(-(ub - ua).y(), (ub - ua).x()) / pixels;
    const int samples = std::max(2, static_cast<int>(std::ceil(pixels / options.layer_map_step)));
    // Sample centres uniform in the image; each stands for 1/samples of the projected edge.
    double run_start = -1;
    auto close_run = [&](double t_end) {
      if (run_start < 0) return;
      // image parameter -> 3-D parameter along the near-clipped edge (perspective division)
      auto to_s = [&](double t) {
        const Eigen::Vector2d u = ua + t * (ub - ua);
        // Solve for s on the segment a_near + s (b_near - a_near) whose projection is u.
        const Eigen::Vector3d d = b_near - a_near;
        const double x = (u.x() - k.cx - k.skew * (u.y() - k.cy) / k.fy) / k.fx, y = (u.y() - k.cy) / k.fy;
        const double denominator_x = d.x() - x * d.z(), denominator_y = d.y() - y * d.z();
        if (std::abs(denominator_x) > std::abs(denominator_y)) return (x * a_near.z() - a_near.x()) / denominator_x;
        return (y * a_near.z() - a_near.y()) / denominator_y;
      };
      const double s0 = range.lo + std::clamp(to_s(run_start), 0.0, 1.0) * (range.hi - range.lo);
      const double s1 = range.lo + std::clamp(to_s(t_end), 0.0, 1.0) * (range.hi - range.lo);
      segments.push_back({static_cast<int>(e), a_object + s0 * (b_object - a_object), a_object + s1 * (b_object - a_object)});
      run_start = -1;
    };
    for (int i = 0; i < samples; ++i) {
      const double t = (i + 0.5) / samples;
      const Eigen::Vector2d u = ua + t * (ub - ua);
      bool visible = false;
      for (double side : {0.0, 0.5, -0.5, 1.0, -1.0}) {  // thin faces are only a pixel or two wide
        const Eigen::Vector2d q = u + side * normal;
        const int col = static_cast<int>(std::lround(q.x())), row = static_cast<int>(std::lround(q.y()));
        if (col < 0 || row < 0 || col >= k.width || row >= k.height) continue;
        const int id = layers.at<int>(row, col);
        visible |= id >= 0 && (id == edge.left_face || id == edge.right_face);
      }
      if (visible && run_start < 0) run_start = static_cast<double>(i) / samples;
      if (!visible) close_run(static_cast<double>(i) / samples);
    }
    close_run(1.0);
  }
  return merge_segments(model, std::move(segments), options.min_segment_length);
}

}  // namespace vigor::scene::detail
