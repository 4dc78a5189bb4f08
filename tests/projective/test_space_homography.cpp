// The space homography of paper §3.4: exact from five points (the T-matrices), by the
// normalised DLT, robust, and the transferred goal independent of the projective basis.
#include <gtest/gtest.h>

#include <random>

#include "synthetic_rig.hpp"
#include "vigor/projective/goal_projection.hpp"
#include "vigor/projective/refusal.hpp"
#include "vigor/projective/space_homography.hpp"
#include "vigor/projective/two_view.hpp"

namespace vigor::projective {
namespace {

Eigen::Matrix4d fixed_scale_and_sign(const Eigen::Matrix4d& H) {
  Eigen::Matrix4d out = H / H.norm();
  Eigen::Index r, c;
  out.cwiseAbs().maxCoeff(&r, &c);
  return out(r, c) < 0 ? Eigen::Matrix4d(-out) : out;
}

Eigen::Matrix4d random_collineation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 16; ++i) H(i % 4, i / 4) += 0.5 * u(rng);
  return H;
}

std::array<Eigen::Vector4d, 5> random_points(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::array<Eigen::Vector4d, 5> X;
  for (auto& x : X) x = Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized();
  return X;
}

// S2_i = mu_i H S1_i with arbitrary nonzero scales, either sign.
std::array<Eigen::Vector4d, 5> mapped(const Eigen::Matrix4d& H,
                                      const std::array<Eigen::Vector4d, 5>& s1,
                                      std::mt19937_64& rng) {
  std::uniform_real_distribution<double> mu(0.2, 5);
  std::array<Eigen::Vector4d, 5> s2;
  for (std::size_t i = 0; i < 5; ++i) s2[i] = (i % 2 ? -1.0 : 1.0) * mu(rng) * (H * s1[i]);
  return s2;
}

TEST(SpaceHomography, FiveExactPointsReproduceAKnownCollineation) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix4d truth = random_collineation(rng);
    const auto s1 = random_points(rng);
    const auto s2 = mapped(truth, s1, rng);
    const Eigen::Matrix4d H = homography_from_five(s1, s2);
    EXPECT_LT((fixed_scale_and_sign(H) - fixed_scale_and_sign(truth)).cwiseAbs().maxCoeff(), 1e-9)
        << "trial " << trial;
    // S2 = H S1, not the other way round.
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_LT((H * s1[i]).normalized().cross3(s2[i].normalized()).norm(), 1e-9);
    }
  }
}

TEST(SpaceHomography, PointsOnThePlaneAtInfinityAreNoSpecialCase) {
  std::mt19937_64 rng(5);
  const Eigen::Matrix4d truth = random_collineation(rng);
  auto s1 = random_points(rng);
  s1[1](3) = 0;  // at infinity
  s1[3](3) = 1e-14;
  const auto s2 = mapped(truth, s1, rng);
  EXPECT_LT((fixed_scale_and_sign(homography_from_five(s1, s2)) - fixed_scale_and_sign(truth))
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
}

TEST(SpaceHomography, FourCoplanarPointsOfTheFiveAreNoBasis) {
  std::mt19937_64 rng(7);
  const Eigen::Matrix4d truth = random_collineation(rng);
  auto s1 = random_points(rng);
  // Points 1, 2, 4 and 5 on the plane x + y - z = 0 (w free): no projective basis.
  for (std::size_t i : {0u, 1u, 3u, 4u}) s1[i](2) = s1[i](0) + s1[i](1);
  const auto s2 = mapped(truth, s1, rng);
  EXPECT_THROW(homography_from_five(s1, s2), Refusal);
  try {
    homography_from_five(s1, s2);
  } catch (const Refusal& e) {
    EXPECT_NE(std::string(e.what()).find("coplanar"), std::string::npos) << e.what();
  }
}

TEST(SpaceHomography, NormalisedDltIsExactOnExactPoints) {
  std::mt19937_64 rng(11);
  const Eigen::Matrix4d truth = random_collineation(rng);
  std::vector<Eigen::Vector4d> s1, s2;
  std::uniform_real_distribution<double> u(-1, 1), mu(0.3, 3);
  for (int i = 0; i < 12; ++i) {
    s1.push_back(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
    s2.push_back(mu(rng) * (truth * s1.back()));
  }
  EXPECT_LT((homography_dlt(s1, s2) - fixed_scale_and_sign(truth)).cwiseAbs().maxCoeff(), 1e-9);
}

// A reconstruction moved into another projective basis G: cameras P G^-1, points G X.
ObservedReconstruction rebased(ObservedReconstruction r, const Eigen::Matrix4d& G) {
  r.left = r.left * G.inverse();
  r.right = r.right * G.inverse();
  for (auto& X : r.points) X = (G * X).normalized();
  return r;
}

struct TwoPairs {
  ObservedReconstruction reference, current;
  Eigen::Vector4d effector_point;  // one control patch, reference frame
  Eigen::Vector2d effector_truth;  // its goal in the current left image
};

TwoPairs make_two_pairs(std::mt19937_64& rng, double sigma_px) {
  const auto scene = test::make_scene(rng, 12);
  const auto rig_ref = test::make_rig(0), rig_cur = test::make_rig(5 * M_PI / 180);
  const Eigen::Isometry3d moved = test::rigid_motion(0.04, -0.03, 8);
  const std::vector<Eigen::Vector3d> off_line = {
      {0.4, 0.1, 0.35}, {0.42, 0.2, 0.3}, {0.45, 0.15, 0.25}, {0.38, 0.12, 0.28}};
  const auto ref =
      test::observe(rig_ref, scene, Eigen::Isometry3d::Identity(), scene.effector, sigma_px, rng);
  const auto cur = test::observe(rig_cur, scene, moved, off_line, sigma_px, rng);
  TwoPairs out;
  auto fill = [](const goal_transfer::StereoObservation& o, ObservedReconstruction& r) {
    std::vector<Eigen::Vector2d> l, rr;
    for (const auto& [id, px] : o.targets[0]) l.push_back(px);
    for (const auto& [id, px] : o.targets[1]) rr.push_back(px);
    const std::size_t targets = l.size();
    for (const auto& [id, px] : o.effector[0]) l.push_back(px);
    for (const auto& [id, px] : o.effector[1]) rr.push_back(px);
    const TwoViewReconstruction tv = reconstruct_two_view(l, rr);
    r.left = tv.left;
    r.right = tv.right;
    for (std::size_t i = 0; i < targets; ++i) {
      r.points.push_back(tv.points[i]);
      r.x_left.push_back(l[i]);
      r.x_right.push_back(rr[i]);
    }
  };
  fill(ref, out.reference);
  fill(cur, out.current);
  out.effector_point = triangulate_optimal(out.reference.left, out.reference.right,
                                           ref.effector[0].at(1), ref.effector[1].at(1), sigma_px)
                           .point;
  out.effector_truth = test::image(rig_cur.left, moved * scene.effector[0]);
  return out;
}

TEST(SpaceHomography, TheTransferredGoalIsTheSameWhateverTheProjectiveBasis) {
  std::mt19937_64 rng(13);
  const TwoPairs pairs = make_two_pairs(rng, 0.05);
  auto goal_in = [&](const Eigen::Matrix4d& G1, const Eigen::Matrix4d& G2) {
    const ObservedReconstruction ref = rebased(pairs.reference, G1),
                                 cur = rebased(pairs.current, G2);
    const SpaceHomography H = estimate_space_homography(ref, cur);
    EXPECT_EQ(H.inlier_count(), 12u);
    const Eigen::Vector4d Y = (G1 * pairs.effector_point).normalized();
    return project_transferred(cur.left, H.H, H.covariance, Y, Eigen::Matrix4d::Zero());
  };
  const GoalPoint plain = goal_in(Eigen::Matrix4d::Identity(), Eigen::Matrix4d::Identity());
  ASSERT_TRUE(plain.valid);
  EXPECT_LT((plain.pixel - pairs.effector_truth).norm(), 0.5);
  for (int trial = 0; trial < 5; ++trial) {
    const GoalPoint other = goal_in(random_collineation(rng), random_collineation(rng));
    ASSERT_TRUE(other.valid);
    EXPECT_LT((other.pixel - plain.pixel).norm(), 1e-4) << "trial " << trial;
    EXPECT_NEAR(other.sigma_px, plain.sigma_px, 1e-3 * plain.sigma_px + 1e-6);
  }
}

TEST(SpaceHomography, ATargetThatMovedOnItsOwnIsAnOutlier) {
  std::mt19937_64 rng(17);
  TwoPairs pairs = make_two_pairs(rng, 0.05);
  // Target 4 knocked off its place: 20 px in both current images, re-triangulated there.
  pairs.current.x_left[4] += Eigen::Vector2d(20, 5);
  pairs.current.x_right[4] += Eigen::Vector2d(20, 5);
  pairs.current.points[4] = triangulate_linear({pairs.current.left, pairs.current.right},
                                               {pairs.current.x_left[4], pairs.current.x_right[4]});
  const SpaceHomography H = estimate_space_homography(pairs.reference, pairs.current);
  EXPECT_FALSE(H.inlier[4]);
  EXPECT_EQ(H.inlier_count(), 11u);
  EXPECT_LT(H.rms_px, 0.2);
}

}  // namespace
}  // namespace vigor::projective
