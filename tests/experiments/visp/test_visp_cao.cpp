// The mock-up exported to ViSP's .cao (Model::export_cao) is what ViSP reads: the same faces,
// oriented so that ViSP sees the front ones, and its edge tracker started at the true pose on a
// clean rendered frame stays there. This is the premise of tracker_vs_visp.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <vigor/scene/model.hpp>
#include <vigor/scene/renderer.hpp>

#include "scenes.hpp"
#include "visp_edge_tracker.hpp"

namespace vigor::experiments {
namespace {

struct CleanScene {
  scene::Model model = scene::load_model(source_path("deploy/models/ship_part.obj"));
  geometry::CameraIntrinsics intrinsics;  // 640x480, f 800, no distortion
  // tracker_jitter's view: 0.30 m, oblique, aimed 6 cm towards +x.
  Eigen::Isometry3d truth = look_at(
      Eigen::Vector3d(0.06, 0, 0.01) + 0.30 * Eigen::Vector3d(0.45, -0.62, 0.65).normalized(),
      Eigen::Vector3d(0.06, 0, 0.01));
  std::string cao = (std::filesystem::temp_directory_path() /
                     ("vigor_test_visp_" + std::to_string(::getpid()) + ".cao"))
                        .string();
  cv::Mat image;

  CleanScene() {
    model.export_cao(cao);
    scene::RenderOptions clean;
    clean.noise_sigma = 0;
    clean.background.textured = false;
    scene::SceneRenderer renderer(model, geometry::CameraModel{intrinsics}, clean);
    image = renderer.render(truth).image;
  }
  ~CleanScene() { std::filesystem::remove(cao); }
};

TEST(VispCao, ViSPReadsEveryFaceOfTheExport) {
  CleanScene scene;
  VispEdgeTracker tracker(scene.cao, scene.intrinsics);
  int loops = 0;
  for (const auto& face : scene.model.faces)
    loops += face.holes.empty() ? 1 : static_cast<int>(face.convex_parts.size());
  EXPECT_EQ(tracker.polygon_count(), loops);
}

TEST(VispCao, TrackerStartedAtTheTruePoseStaysWithinOneMillimetre) {
  CleanScene scene;
  VispEdgeTracker tracker(scene.cao, scene.intrinsics);
  tracker.initialise(scene.image, scene.truth);
  for (int frame = 0; frame < 5; ++frame) {
    const VispTrackResult r = tracker.track(scene.image);
    ASSERT_FALSE(r.lost) << "frame " << frame << ": " << r.reason;
    // Back-facing faces (wrong winding in the export) would leave almost no moving edges.
    EXPECT_GT(r.moving_edges, 100) << "frame " << frame;
    const PoseError e = pose_error(r.camera_from_object, scene.truth);
    EXPECT_LT(e.mm, 1.0) << "frame " << frame;
    EXPECT_LT(e.deg, 0.2) << "frame " << frame;
  }
}

TEST(VispCao, TrackerRefusesADistortedCamera) {
  CleanScene scene;
  geometry::CameraIntrinsics distorted = scene.intrinsics;
  distorted.distortion_model = geometry::DistortionModel::kPlumbBob;
  distorted.distortion = {0.1};
  EXPECT_THROW(VispEdgeTracker(scene.cao, distorted), std::invalid_argument);
}

}  // namespace
}  // namespace vigor::experiments
