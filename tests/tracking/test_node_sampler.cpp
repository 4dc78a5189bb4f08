// Node sampling along projected visible segments.
#include <gtest/gtest.h>

#include "vigor/geometry/se3.hpp"
#include "vigor/edge_tracker/node_sampler.hpp"

namespace vigor::edge_tracker {
namespace {

using geometry::CameraIntrinsics;
using geometry::CameraModel;

// A small object gets a finer spacing (down to min_spacing_px) so that it still carries
// min_nodes nodes; a large one a coarser spacing so that it carries at most max_nodes.
TEST(NodeSampler, SpacingFollowsTheObjectsSizeInTheImage) {
  const CameraModel camera(CameraIntrinsics{});
  const ModelSegment segment{3, {-0.05, 0.0, 0.0}, {0.05, 0.0, 0.0}};
  NodeSamplerConfig config;
  config.spacing_px = 10;
  config.min_spacing_px = 3;
  config.min_nodes = 40;
  config.max_nodes = 60;
  const NodeSampler sampler(config);
  auto nodes_at = [&](double depth, double& spacing) {
    std::vector<TrackingNode> nodes;
    const Eigen::Isometry3d E = geometry::from_translation_rotvec({0, 0, depth}, {0, 0, 0});
    spacing = sampler.sample_into({segment}, E, camera, nodes);
    return static_cast<int>(nodes.size());
  };
  double spacing = 0;
  // 0.1 m at 0.5 m with f = 800: 160 px, 16 nodes at 10 px: finer, 40 nodes at 4 px.
  EXPECT_EQ(nodes_at(0.5, spacing), 40);
  EXPECT_NEAR(spacing, 4.0, 1e-6);
  // At 2 m: 40 px, 13 nodes at the 3 px floor.
  EXPECT_EQ(nodes_at(2.0, spacing), 13);
  EXPECT_DOUBLE_EQ(spacing, 3.0);
  // At 0.1 m: 800 px (the part beyond the border margin drops out), 60 nodes at most.
  EXPECT_LE(nodes_at(0.1, spacing), 60);
  EXPECT_NEAR(spacing, 800.0 / 60, 1e-6);
  // In between: the preferred spacing.
  EXPECT_EQ(nodes_at(0.16, spacing), 50);
  EXPECT_DOUBLE_EQ(spacing, 10.0);
  EXPECT_THROW(NodeSampler({.spacing_px = 10, .min_spacing_px = 12}), std::invalid_argument);
}

TEST(NodeSampler, RegularImageSpacingOnAPerspectiveEdge) {
  const CameraModel camera(CameraIntrinsics{});
  // An edge receding in depth: equal 3-D steps would not be equal image steps.
  const ModelSegment segment{7, {-0.1, 0.02, 0.0}, {0.1, 0.02, 0.3}};
  const Eigen::Isometry3d E = geometry::from_translation_rotvec({0, 0, 0.5}, {0, 0, 0});
  NodeSamplerConfig config;
  config.spacing_px = 10;
  config.min_nodes = 0;  // the preferred spacing whatever the edge's length
  const auto nodes = NodeSampler(config).sample({segment}, E, camera);
  ASSERT_GT(nodes.size(), 10u);
  Eigen::Vector2d a, b;
  camera.project(E * segment.start, a);
  camera.project(E * segment.end, b);
  const double length = (b - a).norm();
  EXPECT_EQ(static_cast<int>(nodes.size()), static_cast<int>(std::floor(length / 10)));
  const double spacing = length / nodes.size();
  for (size_t i = 0; i < nodes.size(); ++i) {
    EXPECT_EQ(nodes[i].edge, 7);
    Eigen::Vector2d p;
    ASSERT_TRUE(camera.project(E * nodes[i].point_object, p));
    EXPECT_LT((p - nodes[i].pixel).norm(), 1e-9);  // the 3-D point projects to the node
    EXPECT_NEAR((nodes[i].pixel - a).norm(), (i + 0.5) * spacing, 1e-6);
    const Eigen::Vector2d tangent = (b - a).normalized();
    EXPECT_NEAR(nodes[i].normal.dot(tangent), 0.0, 1e-9);
    EXPECT_NEAR(nodes[i].normal.norm(), 1.0, 1e-12);
    // n = tangent turned by +90 degrees
    EXPECT_NEAR(nodes[i].normal.x(), -tangent.y(), 1e-9);
  }
}

TEST(NodeSampler, NormalFollowsADistortedCurve) {
  CameraIntrinsics k;
  k.distortion_model = geometry::DistortionModel::kPlumbBob;
  k.distortion = {-0.3, 0.1, 0, 0, 0};
  const CameraModel camera(k);
  const ModelSegment segment{1, {-0.2, 0.15, 0.0}, {0.2, 0.15, 0.0}};
  const Eigen::Isometry3d E = geometry::from_translation_rotvec({0, 0, 0.6}, {0, 0, 0});
  const auto nodes = NodeSampler().sample({segment}, E, camera);
  ASSERT_GT(nodes.size(), 20u);
  for (const auto& node : nodes) {
    // Tangent by finite difference along the 3-D edge at the node.
    const Eigen::Vector3d d = 1e-6 * (segment.end - segment.start);
    Eigen::Vector2d p1, p2;
    camera.project(E * (node.point_object + d), p1);
    camera.project(E * (node.point_object - d), p2);
    EXPECT_NEAR(node.normal.dot((p1 - p2).normalized()), 0.0, 1e-6);
  }
}

TEST(NodeSampler, DropsNodesOutsideTheImageAndBehindTheCamera) {
  const CameraModel camera(CameraIntrinsics{});
  const Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
  // Crosses the near plane: only the part in front of the camera gets nodes.
  const ModelSegment crossing{2, {0.01, 0.01, -0.5}, {0.01, 0.01, 1.0}};
  const ModelSegment behind{3, {0, 0, -1}, {0.1, 0, -1}};
  const ModelSegment wide{4, {-2.0, 0.0, 1.0}, {2.0, 0.0, 1.0}};  // far beyond the image sides
  NodeSamplerConfig config;
  config.border_margin_px = 20;
  const auto nodes = NodeSampler(config).sample({crossing, behind, wide}, E, camera);
  ASSERT_FALSE(nodes.empty());
  bool saw_crossing = false, saw_wide = false;
  for (const auto& node : nodes) {
    EXPECT_NE(node.edge, 3);
    EXPECT_GT((E * node.point_object).z(), 0.0);
    EXPECT_TRUE(camera.in_image(node.pixel, 20));
    saw_crossing |= node.edge == 2;
    saw_wide |= node.edge == 4;
  }
  EXPECT_TRUE(saw_crossing);
  EXPECT_TRUE(saw_wide);
  // An edge seen end-on (along the optical axis through the centre) gives no node... or a
  // degenerate normal: either way nothing non-finite.
  const ModelSegment end_on{5, {0, 0, 0.5}, {0, 0, 0.7}};
  for (const auto& node : NodeSampler().sample({end_on}, E, camera)) {
    EXPECT_TRUE(node.normal.allFinite());
  }
}

}  // namespace
}  // namespace vigor::edge_tracker
