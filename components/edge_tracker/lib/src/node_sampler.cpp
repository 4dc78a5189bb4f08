#include "vigor/edge_tracker/node_sampler.hpp"

#include <cmath>
#include <stdexcept>
#include <vigor/edge_tracker/motion_field.hpp>

namespace vigor::edge_tracker {

namespace {

// Pieces used to measure a projected segment's length (curved when the lens distorts).
constexpr int kLengthPieces = 8;

// Parameter t along the 3-D segment A + t (B - A) whose projection lies at fraction s of the way
// between the (undistorted) projections of A and B: perspective makes them differ.
//   s = t zb / ((1 - t) za + t zb)   =>   t = s za / (s za + (1 - s) zb)
double perspective_parameter(double s, double za, double zb) {
  return s * za / (s * za + (1.0 - s) * zb);
}

}  // namespace

NodeSampler::NodeSampler(NodeSamplerConfig config) : config_(config) {
  if (!(config_.spacing_px > 0.0) || !(config_.near_plane > 0.0) ||
      !(config_.border_margin_px >= 0.0) || !(config_.min_segment_px >= 0.0) ||
      !(config_.min_edge_separation_px >= 0.0)) {
    throw std::invalid_argument("NodeSampler: spacing_px and near_plane must be > 0, margins >= 0");
  }
}

std::vector<TrackingNode> NodeSampler::sample(const std::vector<ModelSegment>& segments,
                                              const Eigen::Isometry3d& camera_from_object,
                                              const geometry::CameraModel& camera) const {
  std::vector<TrackingNode> nodes;
  sample_into(segments, camera_from_object, camera, nodes);
  return nodes;
}

void NodeSampler::sample_into(const std::vector<ModelSegment>& segments,
                              const Eigen::Isometry3d& camera_from_object,
                              const geometry::CameraModel& camera,
                              std::vector<TrackingNode>& out) const {
  out.clear();
  for (const ModelSegment& segment : segments) {
    sample_segment(segment, camera_from_object, camera, out);
  }
  if (config_.min_edge_separation_px > 0.0) drop_unresolvable_pairs(out);
}

void NodeSampler::drop_unresolvable_pairs(std::vector<TrackingNode>& nodes) const {
  // Runs of consecutive nodes of one edge, with the image line through them.
  struct Run {
    size_t begin, end;
    int edge;
    Eigen::Vector2d origin, tangent, normal;
    double length;  // along the tangent, from origin to the last node
  };
  thread_local std::vector<Run> runs;
  thread_local std::vector<char> drop;
  runs.clear();
  for (size_t i = 0; i < nodes.size();) {
    size_t j = i + 1;
    while (j < nodes.size() && nodes[j].edge == nodes[i].edge) ++j;
    Run r{i, j, nodes[i].edge, nodes[i].pixel, {}, nodes[i].normal, 0.0};
    r.tangent = Eigen::Vector2d(nodes[i].normal.y(), -nodes[i].normal.x());
    r.length = (nodes[j - 1].pixel - r.origin).dot(r.tangent);
    if (r.length < 0) {
      r.tangent = -r.tangent;
      r.length = -r.length;
    }
    runs.push_back(r);
    i = j;
  }
  drop.assign(nodes.size(), 0);
  constexpr double kParallelCos = 0.98;
  const double sep = config_.min_edge_separation_px;
  const double reach = 0.5 * config_.spacing_px;  // beyond the other run's end nodes
  bool any = false;
  for (const Run& a : runs) {
    for (const Run& b : runs) {
      if (a.edge == b.edge || std::abs(a.tangent.dot(b.tangent)) < kParallelCos) continue;
      for (size_t k = a.begin; k < a.end; ++k) {
        const Eigen::Vector2d d = nodes[k].pixel - b.origin;
        const double along = d.dot(b.tangent);
        if (std::abs(d.dot(b.normal)) < sep && along > -reach && along < b.length + reach) {
          drop[k] = 1;
          any = true;
        }
      }
    }
  }
  if (!any) return;
  size_t kept = 0;
  for (size_t k = 0; k < nodes.size(); ++k) {
    if (!drop[k]) nodes[kept++] = nodes[k];
  }
  nodes.resize(kept);
}

void NodeSampler::sample_segment(const ModelSegment& segment,
                                 const Eigen::Isometry3d& camera_from_object,
                                 const geometry::CameraModel& camera,
                                 std::vector<TrackingNode>& out) const {
  Eigen::Vector3d a_obj = segment.start, b_obj = segment.end;
  Eigen::Vector3d a = camera_from_object * a_obj, b = camera_from_object * b_obj;
  const double near = config_.near_plane;
  if (a.z() < near && b.z() < near) return;
  // Clip to the near plane (same parameter in both frames: the map is affine).
  if (a.z() < near || b.z() < near) {
    const double t = (near - a.z()) / (b.z() - a.z());
    const Eigen::Vector3d c_obj = a_obj + t * (b_obj - a_obj);
    const Eigen::Vector3d c = a + t * (b - a);
    if (a.z() < near) {
      a_obj = c_obj;
      a = c;
    } else {
      b_obj = c_obj;
      b = c;
    }
  }

  auto point_at = [&](double s, Eigen::Vector3d& p_obj, Eigen::Vector3d& p_cam) {
    const double t = perspective_parameter(s, a.z(), b.z());
    p_obj = a_obj + t * (b_obj - a_obj);
    p_cam = a + t * (b - a);
  };

  // Projected length, piecewise (distortion bends the image of a straight edge).
  double length = 0.0;
  Eigen::Vector2d previous;
  for (int k = 0; k <= kLengthPieces; ++k) {
    Eigen::Vector3d p_obj, p_cam;
    point_at(static_cast<double>(k) / kLengthPieces, p_obj, p_cam);
    Eigen::Vector2d pixel;
    if (!camera.project(p_cam, pixel)) return;
    if (k > 0) length += (pixel - previous).norm();
    previous = pixel;
  }
  if (!(length >= config_.min_segment_px)) return;

  const int count = std::max(1, static_cast<int>(std::floor(length / config_.spacing_px)));
  const Eigen::Vector3d direction_cam = b - a;
  const Eigen::Vector3d direction_object = (b_obj - a_obj).normalized();
  for (int k = 0; k < count; ++k) {
    TrackingNode node;
    node.edge = segment.edge;
    node.direction_object = direction_object;
    Eigen::Vector3d p_cam;
    point_at((k + 0.5) / count, node.point_object, p_cam);
    Matrix23d J;
    if (!camera.project_with_jacobian(p_cam, node.pixel, J)) continue;
    if (!camera.in_image(node.pixel, config_.border_margin_px)) continue;
    if (!projected_edge_normal(J, direction_cam, node.normal)) continue;  // seen end-on
    out.push_back(node);
  }
}

}  // namespace vigor::edge_tracker
