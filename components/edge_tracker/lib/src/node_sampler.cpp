#include "vigor/edge_tracker/node_sampler.hpp"

#include <algorithm>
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
  if (!(config_.min_spacing_px > 0.0 && config_.min_spacing_px <= config_.spacing_px) ||
      config_.min_nodes < 0 || config_.max_nodes < 0 ||
      (config_.max_nodes > 0 && config_.max_nodes < config_.min_nodes)) {
    throw std::invalid_argument(
        "NodeSampler: 0 < min_spacing_px <= spacing_px and 0 <= min_nodes <= max_nodes expected");
  }
}

double NodeSampler::spacing_for(double projected_length_px) const {
  double spacing = config_.spacing_px;
  if (config_.min_nodes > 0 && projected_length_px < config_.min_nodes * spacing) {
    spacing = std::max(config_.min_spacing_px, projected_length_px / config_.min_nodes);
  } else if (config_.max_nodes > 0 && projected_length_px > config_.max_nodes * spacing) {
    spacing = projected_length_px / config_.max_nodes;
  }
  return spacing;
}

std::vector<TrackingNode> NodeSampler::sample(const std::vector<ModelSegment>& segments,
                                              const Eigen::Isometry3d& camera_from_object,
                                              const geometry::CameraModel& camera) const {
  std::vector<TrackingNode> nodes;
  sample_into(segments, camera_from_object, camera, nodes);
  return nodes;
}

double NodeSampler::sample_into(const std::vector<ModelSegment>& segments,
                                const Eigen::Isometry3d& camera_from_object,
                                const geometry::CameraModel& camera,
                                std::vector<TrackingNode>& out) const {
  out.clear();
  thread_local std::vector<ClippedSegment> clipped;
  clipped.clear();
  double length_px = 0;
  for (const ModelSegment& segment : segments) {
    clipped.push_back(clip_and_measure(segment, camera_from_object, camera));
    if (clipped.back().length_px >= config_.min_segment_px) length_px += clipped.back().length_px;
  }
  const double spacing = spacing_for(length_px);
  for (const ClippedSegment& segment : clipped) {
    if (segment.length_px >= config_.min_segment_px && segment.length_px > 0) {
      sample_segment(segment, spacing, camera, out);
    }
  }
  if (config_.min_edge_separation_px > 0.0) drop_unresolvable_pairs(out, spacing);
  return spacing;
}

void NodeSampler::drop_unresolvable_pairs(std::vector<TrackingNode>& nodes,
                                          double spacing_px) const {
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
  const double reach = 0.5 * spacing_px;  // beyond the other run's end nodes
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

NodeSampler::ClippedSegment NodeSampler::clip_and_measure(
    const ModelSegment& segment, const Eigen::Isometry3d& camera_from_object,
    const geometry::CameraModel& camera) const {
  ClippedSegment c;
  c.edge = segment.edge;
  c.a_obj = segment.start;
  c.b_obj = segment.end;
  c.a = camera_from_object * c.a_obj;
  c.b = camera_from_object * c.b_obj;
  const double near = config_.near_plane;
  if (c.a.z() < near && c.b.z() < near) return c;
  // Clip to the near plane (same parameter in both frames: the map is affine).
  if (c.a.z() < near || c.b.z() < near) {
    const double t = (near - c.a.z()) / (c.b.z() - c.a.z());
    const Eigen::Vector3d m_obj = c.a_obj + t * (c.b_obj - c.a_obj);
    const Eigen::Vector3d m = c.a + t * (c.b - c.a);
    if (c.a.z() < near) {
      c.a_obj = m_obj;
      c.a = m;
    } else {
      c.b_obj = m_obj;
      c.b = m;
    }
  }
  // Projected length, piecewise (distortion bends the image of a straight edge).
  double length = 0.0;
  Eigen::Vector2d previous;
  for (int k = 0; k <= kLengthPieces; ++k) {
    const double t =
        perspective_parameter(static_cast<double>(k) / kLengthPieces, c.a.z(), c.b.z());
    Eigen::Vector2d pixel;
    if (!camera.project(c.a + t * (c.b - c.a), pixel)) return c;
    if (k > 0) length += (pixel - previous).norm();
    previous = pixel;
  }
  c.length_px = std::isfinite(length) ? length : 0.0;
  return c;
}

void NodeSampler::sample_segment(const ClippedSegment& segment, double spacing_px,
                                 const geometry::CameraModel& camera,
                                 std::vector<TrackingNode>& out) const {
  const int count = std::max(1, static_cast<int>(std::floor(segment.length_px / spacing_px)));
  const Eigen::Vector3d direction_cam = segment.b - segment.a;
  const Eigen::Vector3d direction_object = (segment.b_obj - segment.a_obj).normalized();
  for (int k = 0; k < count; ++k) {
    TrackingNode node;
    node.edge = segment.edge;
    node.direction_object = direction_object;
    const double t = perspective_parameter((k + 0.5) / count, segment.a.z(), segment.b.z());
    node.point_object = segment.a_obj + t * (segment.b_obj - segment.a_obj);
    const Eigen::Vector3d p_cam = segment.a + t * (segment.b - segment.a);
    Matrix23d J;
    if (!camera.project_with_jacobian(p_cam, node.pixel, J)) continue;
    if (!camera.in_image(node.pixel, config_.border_margin_px)) continue;
    if (!projected_edge_normal(J, direction_cam, node.normal)) continue;  // seen end-on
    out.push_back(node);
  }
}

}  // namespace vigor::edge_tracker
