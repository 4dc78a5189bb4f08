// Normal equations (eqs. 9-11) + IRLS + update (eq. 12) on synthetic measurements.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "vigor/edge_tracker/node_sampler.hpp"
#include "vigor/edge_tracker/pose_solver.hpp"
#include "vigor/geometry/se3.hpp"

namespace vigor::edge_tracker {
namespace {

using geometry::CameraIntrinsics;
using geometry::CameraModel;
using geometry::Vector6d;

// The 12 edges of a 0.2 x 0.15 x 0.1 m box, origin at one corner (all treated as visible).
std::vector<ModelSegment> box_edges() {
  const double x = 0.2, y = 0.15, z = 0.1;
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {x, 0, 0}, {x, y, 0}, {0, y, 0},
                                          {0, 0, z}, {x, 0, z}, {x, y, z}, {0, y, z}};
  const int pairs[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                            {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  std::vector<ModelSegment> out;
  for (int i = 0; i < 12; ++i) out.push_back({i, v[pairs[i][0]], v[pairs[i][1]]});
  return out;
}

const Eigen::Isometry3d kTruth =
    geometry::from_translation_rotvec({-0.1, -0.07, 0.55}, {2.6, 0.35, -0.25});

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// What a perfect 1-D search would report: where the normal through the node meets the true image
// of its edge (a straight line without distortion).
std::vector<Measurement> perfect_measurements(const std::vector<TrackingNode>& nodes,
                                              const CameraModel& camera) {
  std::vector<Measurement> out;
  for (const auto& node : nodes) {
    Eigen::Vector2d p_true, q_true;
    camera.project(kTruth * node.point_object, p_true);
    camera.project(kTruth * (node.point_object + 0.01 * node.direction_object), q_true);
    const Eigen::Vector2d t = q_true - p_true;
    const double d = cross2(p_true - node.pixel, t) / cross2(node.normal, t);
    out.push_back({node, {{d, 50.0}}});
  }
  return out;
}

struct PoseError {
  double translation_m;
  double rotation_rad;
};
PoseError error_of(const Eigen::Isometry3d& E) {
  const Eigen::Isometry3d d = kTruth.inverse() * E;
  return {d.translation().norm(), geometry::so3_log(d.linear()).norm()};
}

Eigen::Isometry3d perturbed(double mm, double deg, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  Vector6d xi;
  for (int i = 0; i < 6; ++i) xi(i) = g(rng);
  xi.head<3>() = xi.head<3>().normalized() * mm * 1e-3;
  xi.tail<3>() = xi.tail<3>().normalized() * deg * M_PI / 180;
  return kTruth * geometry::se3_exp(xi);
}

TEST(PoseSolver, RecoversAKnownSmallMotionAndEveryUpdateReducesTheError) {
  const CameraModel camera(CameraIntrinsics{});
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::Isometry3d start = perturbed(3.0, 1.5, seed);
    const auto nodes = NodeSampler().sample(box_edges(), start, camera);
    ASSERT_GT(nodes.size(), 100u);
    const auto measurements = perfect_measurements(nodes, camera);

    // One Gauss-Newton step at a time: the side of eq. 12 is right iff the error drops each time.
    PoseSolverConfig one_step;
    one_step.max_iterations = 1;
    Eigen::Isometry3d E = start;
    double previous = error_of(E).translation_m + error_of(E).rotation_rad;
    for (int k = 0; k < 4; ++k) {
      const PoseSolution s = PoseSolver(one_step).solve(measurements, E, camera);
      ASSERT_TRUE(s.valid) << s.failure;
      E = s.camera_from_object;
      const double now = error_of(E).translation_m + error_of(E).rotation_rad;
      EXPECT_LT(now, 0.2 * previous + 1e-12) << "step " << k << " seed " << seed;
      previous = now;
    }
    const PoseSolution full = PoseSolver().solve(measurements, start, camera);
    ASSERT_TRUE(full.valid) << full.failure;
    EXPECT_LT(error_of(full.camera_from_object).translation_m, 1e-8);
    EXPECT_LT(error_of(full.camera_from_object).rotation_rad, 1e-8);
    // The statistics are those of the last linearisation, before the final step (< 1 um).
    EXPECT_LT(full.residual_rms_px, 1e-4);
    EXPECT_TRUE(full.converged);
  }
}

TEST(PoseSolver, LeftMultiplicationWouldNotConverge) {
  // The solved alpha is an object-frame twist: applying it on the left (camera frame) is wrong.
  const CameraModel camera(CameraIntrinsics{});
  const Eigen::Isometry3d start = perturbed(3.0, 1.5, 9);
  const auto measurements =
      perfect_measurements(NodeSampler().sample(box_edges(), start, camera), camera);
  PoseSolverConfig one_step;
  one_step.max_iterations = 1;
  const PoseSolution s = PoseSolver(one_step).solve(measurements, start, camera);
  const Vector6d alpha = geometry::se3_log(start.inverse() * s.camera_from_object);
  const Eigen::Isometry3d left = geometry::se3_exp(alpha) * start;
  EXPECT_GT(error_of(left).translation_m, 10 * error_of(s.camera_from_object).translation_m);
}

TEST(PoseSolver, IrlsRejectsThirtyPercentOutliers) {
  const CameraModel camera(CameraIntrinsics{});
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> far(3.0, 12.0);
  std::bernoulli_distribution sign(0.5);
  std::normal_distribution<double> noise(0, 0.1);
  const Eigen::Isometry3d start = perturbed(2.0, 1.0, 4);
  auto measurements =
      perfect_measurements(NodeSampler().sample(box_edges(), start, camera), camera);
  int outliers = 0;
  for (size_t i = 0; i < measurements.size(); ++i) {
    auto& m = measurements[i];
    m.hypotheses[0].offset += noise(rng);
    if (i % 10 < 3) {  // 30 %, spread along every edge
      m.hypotheses[0].offset += sign(rng) ? far(rng) : -far(rng);
      ++outliers;
    }
  }
  const double fraction = static_cast<double>(outliers) / measurements.size();
  ASSERT_GT(fraction, 0.29);

  const PoseSolution robust = PoseSolver().solve(measurements, start, camera);
  ASSERT_TRUE(robust.valid) << robust.failure;
  EXPECT_LT(error_of(robust.camera_from_object).translation_m, 2e-4);
  EXPECT_LT(error_of(robust.camera_from_object).rotation_rad, 1e-3);
  int rejected = 0;
  for (double w : robust.weights) rejected += w < 0.5;
  EXPECT_NEAR(static_cast<double>(rejected) / measurements.size(), fraction, 0.05);

  // Plain least squares (no down-weighting) is pulled away: the test would catch a broken IRLS.
  PoseSolverConfig plain;
  plain.tukey_c = 1e9;
  const PoseSolution ls = PoseSolver(plain).solve(measurements, start, camera);
  ASSERT_TRUE(ls.valid);
  EXPECT_GT(error_of(ls.camera_from_object).translation_m,
            5 * error_of(robust.camera_from_object).translation_m);
}

TEST(PoseSolver, ChoosesTheHypothesisNearestThePrediction) {
  const CameraModel camera(CameraIntrinsics{});
  // Close enough that the true edge is the nearest of each node's hypotheses at the start.
  const Eigen::Isometry3d start = perturbed(0.3, 0.1, 5);
  auto measurements =
      perfect_measurements(NodeSampler().sample(box_edges(), start, camera), camera);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> clutter(4.0, 9.0);
  for (auto& m : measurements) {  // a stronger distractor on one side of every node
    const double d = m.hypotheses[0].offset;
    m.hypotheses.insert(m.hypotheses.begin(), EdgeHypothesis{d + clutter(rng), 90.0});
  }
  const PoseSolution s = PoseSolver().solve(measurements, start, camera);
  ASSERT_TRUE(s.valid) << s.failure;
  EXPECT_LT(error_of(s.camera_from_object).translation_m, 1e-7);
  for (int c : s.chosen) EXPECT_EQ(c, 1);
}

TEST(PoseSolver, CovarianceIsResidualVarianceTimesInverseNormalMatrix) {
  const CameraModel camera(CameraIntrinsics{});
  std::mt19937 rng(8);
  std::normal_distribution<double> noise(0, 0.2);
  // Many trials: the spread of the estimates must match the predicted covariance.
  std::vector<Vector6d> errors;
  geometry::Matrix6d predicted = geometry::Matrix6d::Zero();
  const auto nodes = NodeSampler().sample(box_edges(), kTruth, camera);
  const auto clean = perfect_measurements(nodes, camera);
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    auto m = clean;
    for (auto& x : m) x.hypotheses[0].offset += noise(rng);
    PoseSolverConfig config;
    config.min_sigma_px = 10;  // weights ~1: the covariance formula is exact for least squares
    const PoseSolution s = PoseSolver(config).solve(m, kTruth, camera);
    ASSERT_TRUE(s.valid);
    errors.push_back(geometry::se3_log(kTruth.inverse() * s.camera_from_object));
    predicted += s.covariance / trials;
  }
  geometry::Matrix6d empirical = geometry::Matrix6d::Zero();
  for (const auto& e : errors) empirical += e * e.transpose() / trials;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(std::sqrt(empirical(i, i)), std::sqrt(predicted(i, i)),
                0.25 * std::sqrt(predicted(i, i)))
        << i;
  }
}

TEST(PoseSolver, EstimatesIntrinsicsOnLine) {
  // Truth has a focal length 1.5 % off and a shifted principal point; the tracker starts from
  // the nominal camera and the true pose.
  CameraIntrinsics nominal;
  CameraIntrinsics truth_k = nominal;
  truth_k.fx *= 1.015;
  truth_k.fy *= 1.015;
  truth_k.cx += 4;
  truth_k.cy -= 3;
  const CameraModel true_camera(truth_k), nominal_camera(nominal);
  // Two views' worth of depth variation in one: a box seen obliquely, plus a far copy.
  std::vector<ModelSegment> segments = box_edges();
  for (auto s : box_edges()) {
    s.edge += 100;
    s.start += Eigen::Vector3d(0, 0, 0.4);
    s.end += Eigen::Vector3d(0, 0, 0.4);
    segments.push_back(s);
  }
  Eigen::Isometry3d E = kTruth;
  CameraIntrinsics k = nominal;
  PoseSolverConfig config;
  config.estimate_intrinsics = true;
  config.intrinsics_prior_px = 50;
  config.max_iterations = 20;
  for (int frame = 0; frame < 5; ++frame) {
    const CameraModel camera(k);
    const auto nodes = NodeSampler().sample(segments, E, camera);
    std::vector<Measurement> m;
    for (const auto& node : nodes) {
      Eigen::Vector2d p, q;
      true_camera.project(kTruth * node.point_object, p);
      true_camera.project(kTruth * (node.point_object + 0.01 * node.direction_object), q);
      const double d = cross2(p - node.pixel, q - p) / cross2(node.normal, q - p);
      m.push_back({node, {{d, 50.0}}});
    }
    const PoseSolution s = PoseSolver(config).solve(m, E, camera);
    ASSERT_TRUE(s.valid) << s.failure;
    E = s.camera_from_object;
    k = s.intrinsics;
  }
  EXPECT_NEAR(k.fx, truth_k.fx, 0.5);
  EXPECT_NEAR(k.fy, truth_k.fy, 0.5);
  EXPECT_NEAR(k.cx, truth_k.cx, 0.5);
  EXPECT_NEAR(k.cy, truth_k.cy, 0.5);
  EXPECT_LT(error_of(E).translation_m, 1e-4);
}

TEST(PoseSolver, FailsCleanlyOnTooFewOrDegenerateMeasurements) {
  const CameraModel camera(CameraIntrinsics{});
  EXPECT_FALSE(PoseSolver().solve({}, kTruth, camera).valid);
  // One straight edge cannot fix six degrees of freedom.
  const auto nodes = NodeSampler().sample({box_edges()[0]}, kTruth, camera);
  const auto m = perfect_measurements(nodes, camera);
  const PoseSolution s = PoseSolver().solve(m, kTruth, camera);
  EXPECT_FALSE(s.valid);
  EXPECT_NE(s.failure.find("degenerate"), std::string::npos) << s.failure;
}

TEST(PoseSolver, SumsItsTermsSoTheSameEdgesTwiceHalveTheCovariance) {
  const CameraModel camera(CameraIntrinsics{});
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.2);
  const Eigen::Isometry3d start = perturbed(2.0, 1.0, 6);
  auto measurements =
      perfect_measurements(NodeSampler().sample(box_edges(), start, camera), camera);
  for (auto& m : measurements) m.hypotheses[0].offset += noise(rng);
  const PoseSolver solver;
  const PoseSolution one = solver.solve(measurements, start, camera);
  ASSERT_TRUE(one.valid) << one.failure;

  // solve() is one edge term through the general entry.
  const RobustWeighting weighting{solver.config().min_sigma_px, solver.config().tukey_c,
                                  solver.config().initial_min_sigma_px};
  EdgeTerm<6> edges(measurements, weighting);
  const std::array<MeasurementTerm<6>*, 1> single = {&edges};
  const PoseSolution direct = solver.solve_terms<6>(single, start, camera);
  ASSERT_TRUE(direct.valid) << direct.failure;
  EXPECT_EQ(direct.camera_from_object.matrix(), one.camera_from_object.matrix());
  EXPECT_EQ(direct.covariance, one.covariance);
  EXPECT_EQ(edges.weights(), one.weights);

  // A second term seeing the same edges (two identical cameras): the same pose, twice the
  // information, so half the covariance (up to the degrees of freedom, (W - 6) / (W - 3)).
  EdgeTerm<6> again(measurements, weighting);
  const std::array<MeasurementTerm<6>*, 2> both = {&edges, &again};
  const PoseSolution twice = solver.solve_terms<6>(both, start, camera);
  ASSERT_TRUE(twice.valid) << twice.failure;
  EXPECT_LT(geometry::se3_log(one.camera_from_object.inverse() * twice.camera_from_object).norm(),
            1e-9);
  EXPECT_NEAR(twice.weight_sum, 2 * one.weight_sum, 1e-9);
  const double dof = (one.weight_sum - 6) / (one.weight_sum - 3);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(twice.covariance(i, i), 0.5 * dof * one.covariance(i, i),
                1e-4 * one.covariance(i, i))
        << i;
  }
}

}  // namespace
}  // namespace vigor::edge_tracker
