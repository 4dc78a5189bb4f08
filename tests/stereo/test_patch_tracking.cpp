// The control patches found, identified and tracked in the rendered rig images: identity from
// the layout's geometry (a glint never becomes a patch), sub-pixel centres against the true
// projection, a hidden patch reported invalid while the others carry on, and found again.
#include <gtest/gtest.h>

#include "stereo_fixture.hpp"
#include "vigor/marker_tracker/patch_identifier.hpp"
#include "vigor/marker_tracker/patch_tracker.hpp"

namespace vigor::marker_tracker {
namespace {

using stereo::testing::rig_config;
using stereo::testing::working_pose;

TEST(PatchIdentifier, IdentifiesThePatchesAmongReflections) {
  auto view = sim_camera::RigView::from_config(rig_config());
  const auto q = working_pose();
  for (std::size_t c = 0; c < view.camera_count(); ++c) {
    const geometry::CameraModel camera(view.camera(c).intrinsics);
    const cv::Mat image = view.render(c, q);
    const auto blobs = detect_blobs(image, cv::Rect(0, 0, image.cols, image.rows), {});
    ASSERT_EQ(blobs.size(), 6u);  // four patches, two glints
    std::string why;
    const auto id = identify_patches(blobs, view.patches(), camera, {}, &why);
    ASSERT_TRUE(id) << why;
    const auto truth = view.patch_pixels(c, q);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_LT((blobs[static_cast<std::size_t>(id->blob_of_patch[k])].centre - *truth[k]).norm(),
                0.2)
          << "patch " << k + 1 << " in " << view.camera(c).name;
    }
    EXPECT_GT(id->runner_up_rms_px, 3 * id->pose.rms_px);
  }
}

TEST(PatchIdentifier, ThreeRealPatchesAndAGlintAreNotFour) {
  // Patch 2 hidden: the glints and three patches are five blobs, and no ordering of four of
  // them fits the layout.
  auto view = sim_camera::RigView::from_config(rig_config());
  const geometry::CameraModel camera(view.camera(0).intrinsics);
  const cv::Mat image = view.render(0, working_pose(), {2});
  const auto blobs = detect_blobs(image, cv::Rect(0, 0, image.cols, image.rows), {});
  ASSERT_EQ(blobs.size(), 5u);
  std::string why;
  EXPECT_FALSE(identify_patches(blobs, view.patches(), camera, {}, &why));
  EXPECT_FALSE(why.empty());
}

TEST(PatchTracker, TracksAMovingEffectorThroughAHiddenPatch) {
  auto view = sim_camera::RigView::from_config(rig_config());
  const geometry::CameraModel camera(view.camera(1).intrinsics);
  PatchTracker tracker(view.patches(), camera, {});
  kinematics::JointVector q = working_pose();
  double worst_px = 0;
  for (int frame = 0; frame < 40; ++frame) {
    q(0) += 0.004;  // the effector sweeps sideways, about 4 px a frame
    q(3) += 0.01;   // and rolls
    std::set<std::uint32_t> hidden;
    if (frame >= 10 && frame < 20) hidden = {3};
    const auto o = tracker.update(view.render(1, q, hidden), frame * 40'000'000LL);
    ASSERT_EQ(o.state, PatchTrackState::kTracking) << "frame " << frame << ": " << o.reason;
    const auto truth = view.patch_pixels(1, q);
    for (std::size_t k = 0; k < 4; ++k) {
      const bool should_see = !hidden.count(static_cast<std::uint32_t>(k + 1));
      ASSERT_EQ(o.points[k].valid, should_see) << "frame " << frame << " patch " << k + 1;
      if (should_see) worst_px = std::max(worst_px, (o.points[k].pixel - *truth[k]).norm());
    }
    if (frame > 0) {
      EXPECT_FALSE(o.searched_whole_image) << "frame " << frame;
    }
    if (!hidden.empty()) {
      EXPECT_NE(o.reason.find("patch 3 not seen"), std::string::npos) << o.reason;
    }
  }
  EXPECT_LT(worst_px, 0.15);
}

TEST(PatchTracker, LostPatchesAreSearchedForInTheWholeImage) {
  auto view = sim_camera::RigView::from_config(rig_config());
  const geometry::CameraModel camera(view.camera(0).intrinsics);
  PatchTracker tracker(view.patches(), camera, {});
  kinematics::JointVector q = working_pose();
  ASSERT_EQ(tracker.update(view.render(0, q), 0).state, PatchTrackState::kTracking);
  // Two patches gone: searching, nothing valid.
  const auto lost = tracker.update(view.render(0, q, {1, 2}), 40'000'000);
  EXPECT_EQ(lost.state, PatchTrackState::kSearching);
  for (const auto& p : lost.points) EXPECT_FALSE(p.valid);
  // The effector jumped 60 px meanwhile: found again, by a search of the whole image.
  q(0) += 0.06;
  const auto found = tracker.update(view.render(0, q), 80'000'000);
  EXPECT_EQ(found.state, PatchTrackState::kTracking) << found.reason;
  EXPECT_TRUE(found.searched_whole_image);
  EXPECT_EQ(found.visible, 4u);
}

}  // namespace
}  // namespace vigor::marker_tracker
