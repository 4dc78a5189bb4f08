// The goal through H end to end on synthetic pairs with known truth (paper §3.3): it lands where
// the moved workpiece puts the taught effector, rigid or re-pointed rig, its predicted sigma is
// honest, and every degenerate configuration is refused with its reason.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "synthetic_rig.hpp"
#include "vigor/goal_transfer/goal_computation.hpp"
#include "vigor/projective/refusal.hpp"

namespace vigor::goal_transfer {
namespace {

const std::vector<Eigen::Vector3d> kOffLine = {
    {0.40, 0.10, 0.35}, {0.42, 0.20, 0.30}, {0.45, 0.15, 0.25}, {0.38, 0.12, 0.28}};

struct Case {
  test::SyntheticScene scene;
  test::SyntheticRig reference_rig, current_rig;
  Eigen::Isometry3d moved;
};

Case make_case(std::mt19937_64& rng, int targets, double repoint_deg, bool verging = true) {
  Case c{test::make_scene(rng, targets), test::make_rig(0, verging),
         test::make_rig(repoint_deg * M_PI / 180, verging), test::rigid_motion(0.05, -0.04, 10)};
  return c;
}

// The largest distance of a goal point from the truth, px, and the goal.
std::pair<double, Goal> goal_error(const Case& c, double sigma_px, std::mt19937_64& rng,
                                   const GoalOptions& options = {}) {
  const auto ref = test::observe(c.reference_rig, c.scene, Eigen::Isometry3d::Identity(),
                                 c.scene.effector, sigma_px, rng);
  const auto cur = test::observe(c.current_rig, c.scene, c.moved, kOffLine, sigma_px, rng);
  const Goal goal = compute_goal(ref, cur, options);
  double worst = 0;
  const projective::Matrix34* cams[2] = {&c.current_rig.left, &c.current_rig.right};
  for (std::size_t cam = 0; cam < 2; ++cam) {
    EXPECT_EQ(goal.points[cam].size(), 4u);
    for (const auto& [id, g] : goal.points[cam]) {
      const Eigen::Vector2d truth = test::image(*cams[cam], c.moved * c.scene.effector[id - 1]);
      worst = std::max(worst, (g.pixel - truth).norm());
    }
  }
  return {worst, goal};
}

std::string refusal_of(const StereoObservation& ref, const StereoObservation& cur,
                       const GoalOptions& options = {}) {
  try {
    compute_goal(ref, cur, options);
  } catch (const projective::Refusal& e) {
    return e.what();
  }
  return "";
}

TEST(GoalComputation, ExactPointsGiveTheExactGoalRigidOrRepointed) {
  for (double repoint : {0.0, 10.0}) {
    std::mt19937_64 rng(1);
    const Case c = make_case(rng, 8, repoint);
    EXPECT_LT(goal_error(c, 0.0, rng).first, 1e-6) << "re-pointed " << repoint << " deg";
  }
}

TEST(GoalComputation, ANoisyGoalLandsWithinItsPredictedSigma) {
  std::mt19937_64 rng(2);
  double sum_ratio2 = 0;
  int count = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Case c = make_case(rng, 12, trial % 2 ? 8.0 : 0.0);
    const auto ref = test::observe(c.reference_rig, c.scene, Eigen::Isometry3d::Identity(),
                                   c.scene.effector, 0.1, rng);
    const auto cur = test::observe(c.current_rig, c.scene, c.moved, kOffLine, 0.1, rng);
    const Goal goal = compute_goal(ref, cur);
    EXPECT_EQ(goal.targets_used.size(), 12u);
    EXPECT_GT(goal.detector_sigma_px, 0.05);
    EXPECT_LT(goal.detector_sigma_px, 0.2);
    const projective::Matrix34* cams[2] = {&c.current_rig.left, &c.current_rig.right};
    for (std::size_t cam = 0; cam < 2; ++cam) {
      for (const auto& [id, g] : goal.points[cam]) {
        const Eigen::Vector2d truth = test::image(*cams[cam], c.moved * c.scene.effector[id - 1]);
        const double e = (g.pixel - truth).norm();
        EXPECT_LT(e, 6 * g.sigma_px + 1e-9);
        // The error along the worst direction over its sigma: about 1 when sigma is honest
        // (|e|^2 has two components, sigma the larger: the ratio's mean square is at most 2).
        sum_ratio2 += e * e / (g.sigma_px * g.sigma_px);
        ++count;
      }
    }
  }
  const double ratio = std::sqrt(sum_ratio2 / count);
  std::cout << "rms of error over predicted sigma: " << ratio << " over " << count
            << " goal points\n";
  EXPECT_GT(ratio, 0.5);
  EXPECT_LT(ratio, 1.6);
}

TEST(GoalComputation, ParallelCamerasPutTheEpipolesAtInfinityAndStillWork) {
  std::mt19937_64 rng(3);
  const Case c = make_case(rng, 10, 0.0, /*verging=*/false);
  EXPECT_LT(goal_error(c, 0.0, rng).first, 1e-6);
  EXPECT_LT(goal_error(c, 0.05, rng).first, 0.5);
}

TEST(GoalComputation, FewerThanFiveTargetsAreRefused) {
  std::mt19937_64 rng(4);
  // Four targets and four patches: F has its 8 matches, H only 4 points.
  const Case c = make_case(rng, 4, 0);
  const std::string why =
      refusal_of(test::observe(c.reference_rig, c.scene, Eigen::Isometry3d::Identity(),
                               c.scene.effector, 0.05, rng),
                 test::observe(c.current_rig, c.scene, c.moved, kOffLine, 0.05, rng));
  EXPECT_NE(why.find("only 4 points"), std::string::npos) << why;
}

TEST(GoalComputation, FewerThanEightMatchesInAPairAreRefused) {
  std::mt19937_64 rng(5);
  const Case c = make_case(rng, 6, 0);
  auto ref = test::observe(c.reference_rig, c.scene, Eigen::Isometry3d::Identity(),
                           c.scene.effector, 0.05, rng);
  auto cur = test::observe(c.current_rig, c.scene, c.moved, kOffLine, 0.05, rng);
  cur.effector[1].clear();  // the effector out of the right image: 6 matches in that pair
  const std::string why = refusal_of(ref, cur);
  EXPECT_NE(why.find("current pair: only 6 points matched"), std::string::npos) << why;
}

TEST(GoalComputation, CollinearTargetsAreRefused) {
  std::mt19937_64 rng(6);
  Case c = make_case(rng, 8, 0);
  for (std::size_t i = 0; i < c.scene.targets.size(); ++i) {
    c.scene.targets[i] = Eigen::Vector3d(0.3 + 0.05 * static_cast<double>(i), -0.2, 0.0);
  }
  const std::string why =
      refusal_of(test::observe(c.reference_rig, c.scene, Eigen::Isometry3d::Identity(),
                               c.scene.effector, 0.05, rng),
                 test::observe(c.current_rig, c.scene, c.moved, kOffLine, 0.05, rng));
  EXPECT_NE(why.find("collinear"), std::string::npos) << why;
}

TEST(GoalComputation, CoplanarTargetsAreRefused) {
  std::mt19937_64 rng(7);
  Case c = make_case(rng, 12, 0);
  for (auto& t : c.scene.targets) t.z() = 0;  // all on the plate, the patches above it
  const std::string why =
      refusal_of(test::observe(c.reference_rig, c.scene, Eigen::Isometry3d::Identity(),
                               c.scene.effector, 0.05, rng),
                 test::observe(c.current_rig, c.scene, c.moved, kOffLine, 0.05, rng));
  EXPECT_NE(why.find("near one plane"), std::string::npos) << why;
}

TEST(GoalComputation, ASceneOnOnePlaneLeavesFUndetermined) {
  std::mt19937_64 rng(8);
  Case c = make_case(rng, 12, 0);
  for (auto& t : c.scene.targets) t.z() = 0;
  for (auto& e : c.scene.effector) e.z() = 0;  // the effector laid on the plate too
  std::vector<Eigen::Vector3d> flat_off_line = kOffLine;
  for (auto& e : flat_off_line) e.z() = 0;
  const std::string why =
      refusal_of(test::observe(c.reference_rig, c.scene, Eigen::Isometry3d::Identity(),
                               c.scene.effector, 0.05, rng),
                 test::observe(c.current_rig, c.scene, c.moved, flat_off_line, 0.05, rng));
  EXPECT_NE(why.find("leave F undetermined"), std::string::npos) << why;
}

TEST(GoalComputation, AGoalMoreUncertainThanTheLimitIsRefused) {
  std::mt19937_64 rng(9);
  const Case c = make_case(rng, 8, 0);
  GoalOptions options;
  options.max_sigma_px = 0.001;
  const std::string why =
      refusal_of(test::observe(c.reference_rig, c.scene, Eigen::Isometry3d::Identity(),
                               c.scene.effector, 0.1, rng),
                 test::observe(c.current_rig, c.scene, c.moved, kOffLine, 0.1, rng), options);
  EXPECT_NE(why.find("too uncertain"), std::string::npos) << why;
}

}  // namespace
}  // namespace vigor::goal_transfer
