// BSP hidden-line removal against a brute-force ray-casting reference (paper §2.3.1-2.3.2).

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <vigor/scene/bsp.hpp>

#include "test_support.hpp"

namespace vigor::scene {
namespace {

using test::random_view;

// The layer map only knows what is in the image.
bool whole_model_in_image(const Model& model, const Eigen::Isometry3d& pose, const geometry::CameraModel& camera) {
  for (const auto& v : model.vertices) {
    Eigen::Vector2d pixel;
    if (!camera.project(pose * v, pixel) || !camera.in_image(pixel, 2)) return false;
  }
  return true;
}

struct ViewStats {
  std::vector<double> errors;
  int views = 0;
  int worst_view = -1;
  double worst_relative_error = 0;
};

// On `count` random views, compares the BSP's visible edge length with the ray-casting reference.
ViewStats compare_with_raycast(const Model& model, const BspTree& tree, VisibilityMethod method, int count,
                               unsigned seed, double d0, double d1, double min_elevation, double tolerance) {
  std::mt19937 rng(seed);
  const auto camera = test::default_camera();
  VisibilityOptions options;
  options.method = method;
  ViewStats stats;
  while (stats.views < count) {
    const int i = stats.views;
    const Eigen::Isometry3d pose = random_view(rng, d0, d1, min_elevation);
    if (method == VisibilityMethod::kLayerMap && !whole_model_in_image(model, pose, camera)) continue;
    const double reference = total_length(visible_segments_raycast(model, pose, 2e-4));
    const double bsp = total_length(tree.visible_segments(pose, camera, options));
    const double error = std::abs(bsp - reference) / reference;
    stats.errors.push_back(error);
    EXPECT_LT(error, tolerance) << "view " << i << ": BSP " << bsp << " m, ray casting " << reference << " m";
    if (error > stats.worst_relative_error) {
      stats.worst_relative_error = error;
      stats.worst_view = i;
    }
    ++stats.views;
  }
  return stats;
}

TEST(BspVisibility, ShipPartMatchesRayCastingOn200Views) {
  const Model model = load_obj(test::ship_part_path());
  const BspTree tree(model);
  const ViewStats stats =
      compare_with_raycast(model, tree, VisibilityMethod::kExactClipping, 200, 11, 0.25, 0.6, 0.15, 0.01);
  RecordProperty("worst_relative_error", std::to_string(stats.worst_relative_error));
  std::printf("ship part: worst relative error %.5f (view %d)\n", stats.worst_relative_error, stats.worst_view);
}

TEST(BspVisibility, CombMatchesRayCastingOn200Views) {
  const Model model = load_obj(test::comb_path());
  const BspTree tree(model);
  // The comb is closed: any direction, including from below.
  const ViewStats stats =
      compare_with_raycast(model, tree, VisibilityMethod::kExactClipping, 200, 12, 0.25, 0.6, -1.5, 0.01);
  std::printf("comb: worst relative error %.5f (view %d)\n", stats.worst_relative_error, stats.worst_view);
}

TEST(BspVisibility, PerEdgeLengthsMatchRayCasting) {
  const Model model = load_obj(test::comb_path());
  const BspTree tree(model);
  const auto camera = test::default_camera();
  std::mt19937 rng(5);
  for (int i = 0; i < 40; ++i) {
    const Eigen::Isometry3d pose = random_view(rng, 0.25, 0.5, 0.1);
    const auto reference = length_per_edge(model, visible_segments_raycast(model, pose, 1e-4));
    const auto bsp = length_per_edge(model, tree.visible_segments(pose, camera));
    for (size_t e = 0; e < model.edges.size(); ++e)
      EXPECT_NEAR(bsp[e], reference[e], 5e-4) << "view " << i << " edge " << e;
  }
}

TEST(BspVisibility, LayerMapAgreesWithRayCastingWhenThePartIsInTheImage) {
  // Pixel sampling is coarser than the exact clipping: faces seen nearly edge-on (the 6 mm flange
  // edges, the 10 mm plate sides) become thinner than a pixel and vanish from the map, taking
  // their edges with them; typical views agree to a per cent or two.
  const Model model = load_obj(test::ship_part_path());
  const BspTree tree(model);
  ViewStats stats = compare_with_raycast(model, tree, VisibilityMethod::kLayerMap, 60, 13, 0.35, 0.6, 0.5, 0.15);
  std::sort(stats.errors.begin(), stats.errors.end());
  const double median = stats.errors[stats.errors.size() / 2];
  std::printf("layer map: median relative error %.5f, worst %.5f (view %d)\n", median, stats.worst_relative_error,
              stats.worst_view);
  EXPECT_LT(median, 0.02);
}

TEST(BspVisibility, SegmentsLieOnTheirEdgesAndRunAlongThem) {
  const Model model = load_obj(test::ship_part_path());
  const BspTree tree(model);
  std::mt19937 rng(3);
  const Eigen::Isometry3d pose = random_view(rng, 0.3, 0.4, 0.3);
  const auto segments = tree.visible_segments(pose, test::default_camera());
  ASSERT_FALSE(segments.empty());
  for (const auto& s : segments) {
    const Edge& e = model.edges[s.edge];
    ASSERT_TRUE(e.trackable);
    const Eigen::Vector3d a = model.vertices[e.a], b = model.vertices[e.b];
    const Eigen::Vector3d direction = (b - a).normalized();
    EXPECT_LT((s.start - a - (s.start - a).dot(direction) * direction).norm(), 1e-9);
    EXPECT_LT((s.end - a - (s.end - a).dot(direction) * direction).norm(), 1e-9);
    EXPECT_GT((s.end - s.start).dot(direction), 0) << "segment of edge " << s.edge << " runs backwards";
  }
}

TEST(BspVisibility, BackFaceCullingAloneIsWrongOnTheCombButTheBspIsRight) {
  const Model model = load_obj(test::comb_path());
  const BspTree tree(model);
  const auto camera = test::default_camera();
  // Looking along the comb's x axis from above one end: the front faces of the teeth behind the
  // first one are mostly hidden by it.
  const Eigen::Isometry3d pose = test::look_at(Eigen::Vector3d(-0.35, 0.05, 0.12), Eigen::Vector3d(0, 0, 0.05));
  const double reference = total_length(visible_segments_raycast(model, pose, 1e-4));
  const double bsp = total_length(tree.visible_segments(pose, camera));
  const double backface = total_length(visible_segments_backface_only(model, pose));
  std::printf("comb end view: ray casting %.4f m, BSP %.4f m, back-face culling %.4f m\n", reference, bsp, backface);
  EXPECT_NEAR(bsp, reference, 0.01 * reference);
  EXPECT_GT(backface, 1.3 * reference) << "back-face culling should overestimate what is visible";

  // Over random views: back-face culling is often far off, the BSP never.
  std::mt19937 rng(21);
  int backface_wrong = 0;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Isometry3d view = test::random_view(rng, 0.3, 0.5, 0.05);
    const double truth = total_length(visible_segments_raycast(model, view, 2e-4));
    const double naive = total_length(visible_segments_backface_only(model, view));
    const double ours = total_length(tree.visible_segments(view, camera));
    EXPECT_NEAR(ours, truth, 0.01 * truth);
    backface_wrong += std::abs(naive - truth) > 0.05 * truth;
  }
  std::printf("comb: back-face culling off by more than 5%% on %d of 100 views\n", backface_wrong);
  EXPECT_GT(backface_wrong, 30);
}

TEST(BspVisibility, OrderIsPainterConsistentAlongRays) {
  // For rays through the model, the fragments hit must appear in front-to-back order.
  const Model model = load_obj(test::comb_path());
  const BspTree tree(model);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int view = 0; view < 20; ++view) {
    const Eigen::Isometry3d pose = random_view(rng, 0.3, 0.5, -1.5);
    const Eigen::Vector3d eye = pose.inverse().translation();
    const auto order = tree.front_to_back(eye);
    std::vector<int> rank(tree.fragments().size());
    for (size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i);
    for (int ray = 0; ray < 200; ++ray) {
      const Eigen::Vector3d target(0.1 * u(rng), 0.03 * u(rng), 0.05 + 0.05 * u(rng));
      const Eigen::Vector3d d = (target - eye).normalized();
      std::vector<std::pair<double, int>> hits;
      for (size_t f = 0; f < tree.fragments().size(); ++f) {
        const Fragment& fragment = tree.fragments()[f];
        const Eigen::Vector4d& plane = model.faces[fragment.face].plane;
        const double denominator = plane.head<3>().dot(d);
        if (std::abs(denominator) < 1e-12) continue;
        const double t = -(plane.head<3>().dot(eye) + plane[3]) / denominator;
        if (t <= 0) continue;
        const Eigen::Vector3d x = eye + t * d;
        bool inside = true;
        const auto& p = fragment.points;
        for (size_t i = 0; i < p.size() && inside; ++i)
          inside = (p[(i + 1) % p.size()] - p[i]).cross(x - p[i]).dot(plane.head<3>()) > 1e-12;
        if (inside) hits.emplace_back(t, static_cast<int>(f));
      }
      std::sort(hits.begin(), hits.end());
      for (size_t i = 1; i < hits.size(); ++i)
        EXPECT_LT(rank[hits[i - 1].second], rank[hits[i].second]) << "view " << view << " ray " << ray;
    }
  }
}

TEST(BspTree, ShipPartHasTwelvePlanesAndFewSplits) {
  const Model model = load_obj(test::ship_part_path());
  EXPECT_EQ(model.planes.size(), 12u);
  const BspTree tree(model);
  std::printf("ship part BSP: %zu planes, %zu nodes, %zu fragments, %d splits, depth %d\n", model.planes.size(),
              tree.nodes().size(), tree.fragments().size(), tree.split_count(), tree.depth());
  EXPECT_GE(tree.nodes().size(), model.planes.size());
  EXPECT_LE(tree.split_count(), 8);
  // Every face's area is preserved by the splitting.
  std::vector<double> area(model.faces.size(), 0);
  for (const auto& f : tree.fragments()) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < f.points.size(); ++i) n += f.points[i].cross(f.points[(i + 1) % f.points.size()]);
    area[f.face] += 0.5 * n.norm();
  }
  for (size_t f = 0; f < model.faces.size(); ++f) EXPECT_NEAR(area[f], model.face_area(static_cast<int>(f)), 1e-12);
}

TEST(BspVisibility, EdgesBehindTheCameraAreClipped) {
  const Model model = load_obj(test::ship_part_path());
  const BspTree tree(model);
  // Camera inside the part's bounding box looking away: nothing in front but the near-clipped parts.
  const Eigen::Isometry3d pose = test::look_at(Eigen::Vector3d(0, 0, 0.02), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::UnitY());
  for (const auto& s : tree.visible_segments(pose, test::default_camera())) {
    EXPECT_GE((pose * s.start).z(), 1e-3 - 1e-12);
    EXPECT_GE((pose * s.end).z(), 1e-3 - 1e-12);
  }
}

}  // namespace
}  // namespace vigor::scene
