// The simulated rig (the truth): where its cameras are, and that the patches it draws are where
// the layout and the forward kinematics put them.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "stereo_fixture.hpp"
#include "vigor/marker_tracker/blob_detector.hpp"
#include "vigor/scene/bsp.hpp"

namespace vigor::stereo {
namespace {

using testing::rig_config;
using testing::working_pose;

TEST(StereoRig, CamerasAreABaselineApartAndFixateTheLookAtPoint) {
  const auto config = rig_config();
  const auto cameras = config.rig.cameras();
  ASSERT_EQ(cameras.size(), 2u);
  EXPECT_NEAR((cameras[0].base_from_camera.translation() - cameras[1].base_from_camera.translation())
                  .norm(),
              0.4, 1e-9);
  const Eigen::Vector3d target(0.5, 0.0, 0.2);
  for (const auto& c : cameras) {
    const Eigen::Vector3d p = c.base_from_camera.inverse() * target;
    EXPECT_NEAR(p.z(), 2.0, 0.01) << c.name;
    // With the default vergence both optical axes pass through the fixation point.
    EXPECT_LT(std::hypot(p.x(), p.y()) / p.z(), 1e-3) << c.name;
  }
  // Left is left: in the left camera, the right camera's centre is to the right (x > 0).
  EXPECT_GT((cameras[0].base_from_camera.inverse() * cameras[1].base_from_camera.translation()).x(),
            0.3);
}

TEST(RigView, DrawsEveryPatchWhereTheKinematicsPutIt) {
  auto config = rig_config({"render.noise_sigma=0"});
  sim_camera::RigView view = sim_camera::RigView::from_config(config);
  const auto q = working_pose();
  for (std::size_t c = 0; c < view.camera_count(); ++c) {
    const cv::Mat image = view.render(c, q);
    if (std::getenv("VIGOR_SAVE_IMAGES")) {
      cv::imwrite("/tmp/rig_" + view.camera(c).name + ".png", image);
    }
    const auto truth = view.patch_pixels(c, q);
    const auto blobs =
        marker_tracker::detect_blobs(image, cv::Rect(0, 0, image.cols, image.rows), {});
    for (std::size_t k = 0; k < truth.size(); ++k) {
      ASSERT_TRUE(truth[k]) << "patch " << k + 1 << " faces away from " << view.camera(c).name;
      double nearest = 1e9;
      for (const auto& b : blobs) nearest = std::min(nearest, (b.centre - *truth[k]).norm());
      EXPECT_LT(nearest, 0.05) << view.camera(c).name << " patch " << k + 1;
    }
    // The two glints are there too, and are not patches.
    EXPECT_EQ(blobs.size(), truth.size() + 2) << view.camera(c).name;
  }
}

TEST(RigView, TheWorkpieceHidesNoPatchFromEitherCamera) {
  // The renderer draws the effector over the part whatever stands between them; the cell's
  // geometry must make that true: no face of the block crosses a camera's ray to a patch.
  const auto config = rig_config();
  const auto view = sim_camera::RigView::from_config(config);
  const scene::Model block = scene::load_model(config.model_file);
  const auto arm = kinematics::rx90_model();
  for (const auto& q : {kinematics::rx90_ready_joints(), working_pose()}) {
    const Eigen::Isometry3d part_from_flange =
        view.base_from_part().inverse() * arm.base_from_flange(q);
    for (std::size_t c = 0; c < view.camera_count(); ++c) {
      const Eigen::Vector3d eye =
          view.base_from_part().inverse() * view.camera(c).base_from_camera.translation();
      for (std::size_t k = 0; k < view.patches().size(); ++k) {
        EXPECT_FALSE(scene::segment_crosses_model(block, eye,
                                                  part_from_flange * view.patches().positions[k]))
            << "patch " << k + 1 << " hidden from " << view.camera(c).name;
      }
    }
  }
}

TEST(RigView, HiddenPatchIsNotDrawn) {
  auto config = rig_config({"render.noise_sigma=0", "rig.reflections=[]"});
  sim_camera::RigView view = sim_camera::RigView::from_config(config);
  const cv::Mat image = view.render(0, working_pose(), {2});
  const auto blobs = marker_tracker::detect_blobs(image, cv::Rect(0, 0, image.cols, image.rows), {});
  EXPECT_EQ(blobs.size(), 3u);
}

}  // namespace
}  // namespace vigor::stereo
