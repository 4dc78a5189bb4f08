// The image-based servo law of paper §3.2 in a kinematic loop: the effector moves exactly as the
// screw says (base_from_flange <- exp(xi^ dt) base_from_flange, the gateway's contract), the
// cameras see the patches where they truly are, and the law must bring the image points onto
// the goal, in stereo and with one camera, and refuse with too few patches.
#include <gtest/gtest.h>

#include "stereo_fixture.hpp"
#include "vigor/geometry/se3.hpp"
#include "vigor/ibvs_servo/interaction_matrix.hpp"
#include "vigor/ibvs_servo/patch_points.hpp"
#include "vigor/ibvs_servo/stereo_ibvs_law.hpp"

namespace vigor::ibvs_servo {
namespace {

using stereo::testing::rig_config;

struct Loop {
  std::vector<cell::RigCamera> cameras = rig_config().rig.cameras();
  std::vector<geometry::CameraModel> models;
  stereo::PatchLayout layout = stereo::testing::default_layout();
  Loop() {
    for (const auto& c : cameras) models.emplace_back(c.intrinsics);
  }

  std::map<std::uint32_t, Eigen::Vector2d> project(std::size_t c, const Eigen::Isometry3d& flange,
                                                   const std::set<std::uint32_t>& hidden = {}) const {
    std::map<std::uint32_t, Eigen::Vector2d> out;
    for (std::size_t k = 0; k < layout.size(); ++k) {
      const auto id = stereo::PatchLayout::id_of(k);
      if (hidden.count(id)) continue;
      Eigen::Vector2d px;
      if (models[c].project(cameras[c].base_from_camera.inverse() * flange * layout.positions[k], px)) {
        out[id] = px;
      }
    }
    return out;
  }

  // Runs the loop from `start` to the image of `goal`, with cameras `use`; returns the final
  // pose error (m) and the number of steps.
  std::pair<double, int> run(Eigen::Isometry3d flange, const Eigen::Isometry3d& goal,
                             const std::vector<std::size_t>& use, const IbvsGains& gains,
                             double* first_error = nullptr, double* final_error = nullptr,
                             const std::set<std::uint32_t>& hidden = {}) const {
    const double dt = 0.04;
    int step = 0;
    for (; step < 1500; ++step) {
      std::vector<CameraFeatures> features;
      std::vector<CameraPatches> seen;
      for (std::size_t c : use) {
        CameraFeatures f;
        f.camera_from_base = cameras[c].base_from_camera.inverse();
        f.alpha_u = cameras[c].intrinsics.fx;
        f.alpha_v = cameras[c].intrinsics.fy;
        f.observed = project(c, flange, hidden);
        f.goal = project(c, goal);
        features.push_back(f);
        seen.push_back({&models[c], f.camera_from_base, f.observed});
      }
      const PatchPoints points = locate_patches(seen, layout, std::nullopt);
      const IbvsCommand cmd = compute_ibvs_command(features, points.in_base, gains);
      EXPECT_TRUE(cmd.refusal.empty()) << cmd.refusal;
      if (step == 0 && first_error) *first_error = cmd.error_rms_px;
      if (final_error) *final_error = cmd.error_rms_px;
      if (cmd.error_rms_px < 1e-3) break;
      flange = geometry::se3_exp(cmd.screw * dt) * flange;
    }
    return {(flange.translation() - goal.translation()).norm(), step};
  }
};

Eigen::Isometry3d goal_pose() {
  return kinematics::rx90_model().base_from_flange(stereo::testing::working_pose());
}

Eigen::Isometry3d start_pose() {
  return geometry::se3_exp((geometry::Vector6d() << 0.04, -0.06, 0.03, 0.1, -0.15, 0.2).finished()) *
         goal_pose();
}

TEST(ImageJacobian, PredictsThePointsMotionUnderAScrew) {
  Loop loop;
  const Eigen::Isometry3d T = goal_pose();
  geometry::Vector6d xi;
  xi << 0.02, -0.01, 0.03, 0.1, -0.2, 0.05;
  const double h = 1e-7;
  const Eigen::Isometry3d moved = geometry::se3_exp(xi * h) * T;
  const Eigen::Isometry3d camera_from_base = loop.cameras[0].base_from_camera.inverse();
  for (const auto& p : loop.layout.positions) {
    const Eigen::Vector3d pc = camera_from_base * T * p;
    // Ideal pinhole pixels (no distortion in the default rig).
    const Matrix26 J = point_image_jacobian(pc, 1800, 1800) * screw_transform(camera_from_base);
    Eigen::Vector2d a, b;
    ASSERT_TRUE(loop.models[0].project(pc, a));
    ASSERT_TRUE(loop.models[0].project(camera_from_base * moved * p, b));
    const Eigen::Vector2d measured = (b - a) / h;
    EXPECT_LT((J * xi - measured).norm(), 1e-3 * measured.norm())
        << measured.transpose() << " predicted " << (J * xi).transpose();
  }
}

TEST(StereoIbvsLaw, ConvergesWithBothCamerasAndWithOne) {
  Loop loop;
  IbvsGains gains;
  gains.max_linear_m_s = 0.1;
  gains.max_angular_rad_s = 0.5;
  double first = 0, last = 0;
  const auto [stereo_error, stereo_steps] =
      loop.run(start_pose(), goal_pose(), {0, 1}, gains, &first, &last);
  EXPECT_GT(first, 20.0);  // a real displacement
  EXPECT_LT(last, 1e-3);
  EXPECT_LT(stereo_error, 1e-5);
  const auto [mono_error, mono_steps] = loop.run(start_pose(), goal_pose(), {1}, gains, &first, &last);
  EXPECT_LT(last, 1e-3);
  EXPECT_LT(mono_error, 1e-4);
  EXPECT_LT(stereo_steps, 1500);
  EXPECT_LT(mono_steps, 1500);
}

TEST(StereoIbvsLaw, ConvergesOnThreePatches) {
  Loop loop;
  double last = 0;
  const auto [error, steps] =
      loop.run(start_pose(), goal_pose(), {0, 1}, IbvsGains{}, nullptr, &last, {2});
  EXPECT_LT(last, 1e-3);
  EXPECT_LT(error, 1e-4);
  EXPECT_LT(steps, 1500);
}

TEST(StereoIbvsLaw, ClampKeepsTheDirectionAndTooFewPatchesGiveZero) {
  Loop loop;
  CameraFeatures f;
  f.camera_from_base = loop.cameras[0].base_from_camera.inverse();
  f.alpha_u = f.alpha_v = 1800;
  f.observed = loop.project(0, start_pose());
  f.goal = loop.project(0, goal_pose());
  std::vector<CameraPatches> seen = {{&loop.models[0], f.camera_from_base, f.observed}};
  const auto points = locate_patches(seen, loop.layout, std::nullopt);
  IbvsGains free_gains;
  free_gains.max_linear_m_s = 100;
  free_gains.max_angular_rad_s = 100;
  const IbvsCommand unclamped = compute_ibvs_command({f}, points.in_base, free_gains);
  IbvsGains tight;
  tight.max_linear_m_s = 0.01;
  tight.max_angular_rad_s = 0.02;
  const IbvsCommand clamped = compute_ibvs_command({f}, points.in_base, tight);
  ASSERT_TRUE(clamped.saturated);
  EXPECT_FALSE(unclamped.saturated);
  EXPECT_LT(clamped.screw.tail<3>().norm(), 0.02 + 1e-12);
  EXPECT_NEAR(clamped.screw.normalized().dot(unclamped.screw.normalized()), 1.0, 1e-12);
  // Two patches left: no screw.
  CameraFeatures two = f;
  two.observed.erase(1);
  two.observed.erase(2);
  const IbvsCommand refused = compute_ibvs_command({two}, points.in_base, IbvsGains{});
  EXPECT_FALSE(refused.refusal.empty());
  EXPECT_EQ(refused.screw, geometry::Vector6d::Zero());
}

}  // namespace
}  // namespace vigor::ibvs_servo
